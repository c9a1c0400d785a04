// The training course as data (issue 15): the exercises, their levels and
// pass criteria, and the tip's material limits, read from one file,
// assets/training/course.json, and validated like the parameter files
// (unknown keys, wrong types and out-of-range values are one-line errors
// naming the file, the key, the value and the range; docs/training.md lists
// the keys). Nothing about an exercise lives anywhere else.
//
// Every level holds what makes it harder: the scaling (alpha_p, alpha_f: a
// smaller margin between the hand's travel and the slave's), parameter
// overrides of the preset (deflection noise, stage drift, a stiffer or
// stickier sample), the tolerance, the time limit, and `link_delay_s`, the
// hook for the network link (issue "network"): it must be 0 until a link
// component exists, and the attempt runner refuses anything else with one
// line saying so.
#pragma once

#include <string>
#include <vector>

#include "physics/core/json.hpp"

namespace telenano::training {

enum class ExerciseKind { approach, touch, indent, discriminate, follow, push, assemble };
const char* exercise_kind_name(ExerciseKind kind);

// The tip's material limits for the damage model (tip_damage.hpp).
struct TipMaterial {
  std::string name;                  // "silicon"
  double yield_strength_Pa = 0;      // Y: first yield under the Hertz pressure at p0 = 1.60 Y
  double fracture_strength_Pa = 0;   // sigma_f: tensile fracture at the trailing contact edge
  std::string source;                // where the values come from
};

// A particle and where it must go (push, assemble), sample frame [m].
struct ParticleGoal {
  double x_m = 0, y_m = 0;           // particle centre at the start
  double target_x_m = 0, target_y_m = 0;
};

struct ExerciseLevel {
  int level = 1;
  std::string preset;                // parameter set (assets/params/<preset>.json)
  std::string overrides;             // "key=value,..." on top of it (noise, drift, sample)
  double alpha_p = 0, alpha_f = 0;   // linear scaling (Eq. 5.1)
  double K_f = 10;                   // FRS force gain (Eq. 5.15)
  double time_limit_s = 0;           // the attempt ends (and fails) here
  double link_delay_s = 0;           // network link hook: 0 until the link lands
  double initial_gap_m = 100e-9;     // tip above the surface at the start (normal-axis exercises)
  // Targets and tolerances (which ones an exercise uses: docs/training.md).
  double target_gap_m = 0;           // approach: hold the gap here ...
  double target_depth_m = 0;         // indent: the indentation to reach
  double tolerance_m = 0;            // ... within +- this
  double target_force_N = 0;         // touch, follow: slave force to hold
  double force_tolerance_N = 0;      // ... within +- this
  double hold_s = 0;                 // approach, touch, indent: how long
  // discriminate: the hidden regions (one value each) and what to judge.
  std::vector<double> region_moduli_Pa;      // sample Young's modulus per region
  std::vector<double> region_work_J_per_m2;  // work of adhesion per region (stickiest)
  std::string judge = "softest";             // softest | stickiest
  // follow: the grating and the scan.
  double grating_pitch_m = 2e-6, grating_step_m = 20e-9;
  double scan_length_m = 0, scan_speed_m_per_s = 0;
  // push, assemble: the particles, their targets and the target circle.
  std::vector<ParticleGoal> particles;
  double target_radius_m = 0;
  // Guidance (haptic fixtures at full strength, faded by proficiency).
  double guidance_wall_stiffness_N_per_m = 0;  // soft wall above the target depth / force (master side)
  double guidance_force_N = 0;                 // guiding force along the planned push path (largest)
};

struct Exercise {
  std::string id;
  ExerciseKind kind = ExerciseKind::approach;
  std::string title, skill, instructions;
  std::string pass_criteria;         // in words, for people (the code's criteria: scoring.cpp)
  std::string proficiency;           // what being proficient means here
  int proficiency_passes = 3;        // consecutive passes that make a trainee proficient
  std::vector<ExerciseLevel> levels; // level 1, 2, ... in order
};

struct Course {
  std::string name;
  int version = 1;
  std::string origin;                // the file it was read from
  TipMaterial tip;
  std::vector<Exercise> exercises;
  // The exercise by id; InputError listing the ids otherwise.
  const Exercise& exercise(const std::string& id) const;
  // "approach|touch|..." for messages and --help.
  std::string exercise_ids() const;
};

const ExerciseLevel& level_of(const Exercise& exercise, int level);  // InputError when absent

// Reads and validates a course file; telenano::InputError / FileError with
// one line naming the file and the key.
Course load_course(const std::string& path);
Course course_from_json(const json::Value& doc, const std::string& origin);
// assets/training/course.json (edge::assets_dir()).
const Course& default_course();

// `telenano train list`: {"exercises": [...]}.
json::Value course_to_json(const Course& course);

}  // namespace telenano::training
