// One attempt at an exercise, headless (issue 15): the exercise's slave (the
// Nano Simulator's z axis, or the task rig's push axis), the virtual
// linear-motor master with the operator's hand on it (an operator model or a
// force script), the FRS controller and safety of the Teleoperator on the
// simulated clock; then the metrics, the tip-damage events, the score and
// whether it passed (scoring.hpp).
//
// The attempt also drives the exercise's display and its haptic fixtures
// (guidance: a soft wall above the target depth or force, a guiding force
// along the planned push path; strength 0..1, faded by proficiency.hpp).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "app/training/course.hpp"
#include "app/training/tip_damage.hpp"

namespace telenano::training {

struct AttemptOptions {
  int level = 1;
  std::string operator_spec = "builtin:expert";  // builtin:expert | builtin:novice | FILE.csv (t_s,F_N)
  std::uint64_t seed = 1;
  double guidance = 0;          // fixture strength, 0 (off) .. 1 (full)
  int answer = -1;              // discriminate with a force script: the region named (0-based)
  double rate_hz = 1000;
};

// One row of the attempt's trace (attempt.csv), every `trace_every` ticks.
struct AttemptSample {
  double t_s = 0;
  double master_x_m = 0, hand_F_N = 0, felt_F_N = 0, fixture_F_N = 0;
  double slave_F_N = 0, gap_m = 0, depth_m = 0, remaining_m = 0, tip_radius_m = 0;
  int region = 0;
  bool contact = false;
};

// What an attempt measured (docs/training.md "Metrics").
struct AttemptMetrics {
  double time_s = 0;
  double peak_force_N = 0;          // largest |tip force| (slave)
  int tip_damage_events = 0;
  double position_error_m = std::numeric_limits<double>::quiet_NaN();  // NaN: no target
  double path_length_m = 0;         // master
  double normalized_jerk = 0;       // master (motion_metrics.hpp)
  // Exercise-specific, in order (name with unit, value).
  std::vector<std::pair<std::string, double>> extra;
  double extra_value(const std::string& key, double fallback = 0) const;
};

struct Attempt {
  std::string exercise;
  int level = 1;
  std::string operator_name;        // builtin:expert, or the file
  std::uint64_t seed = 1;
  double guidance = 0;
  bool completed = false;           // the task's goal was reached (before scoring)
  bool passed = false;
  double score = 0;
  double pass_score = 0;            // the level's proficiency benchmark (from the expert)
  AttemptMetrics metrics;
  std::vector<DamageEvent> damage;
  std::vector<std::string> failures;  // why it did not pass (empty when passed)
  std::vector<std::string> notes;
  std::vector<AttemptSample> trace;
};

// Runs one attempt. InputError for a bad level, operator or option.
Attempt run_attempt(const Course& course, const Exercise& exercise, const AttemptOptions& options);

// The attempt as JSON (without the trace) and the trace as CSV.
std::string attempt_trace_csv_header();
void write_attempt_csv(const std::string& path, const Attempt& attempt);

}  // namespace telenano::training
