// The operator's hand on the virtual device (training mode, tests, scenarios):
// - a scripted force profile, from a CSV file of t_s,F_N or a built-in shape
//   (press-hold-release, ramp, sine);
// - a spring between a cursor (mouse or keyboard) and the arm.
// Positive force pushes the arm toward the sample (master_device.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "haptics/devices/master_device.hpp"

namespace telenano::haptics {

// Built-in force shapes. Before start_s the force is zero.
//  press-hold-release: smooth rise to peak_N over rise_s, hold for hold_s,
//                      smooth fall to zero over fall_s (the finger lifts).
//  ramp:               linear rise to peak_N over rise_s, then held.
//  sine:               offset_N + peak_N sin(2 pi (t - start_s) / period_s).
struct BuiltinProfile {
  enum class Shape { PressHoldRelease, Ramp, Sine };
  Shape shape = Shape::PressHoldRelease;
  double peak_N = 1.0;
  double start_s = 0.8;
  double rise_s = 0.5;
  double hold_s = 3.0;
  double fall_s = 0.3;
  double period_s = 4.0;
  double offset_N = 0.0;
};

// Parse "NAME[,key=value...]" (NAME = press-hold-release|ramp|sine; keys as the
// fields above, e.g. "sine,peak_N=2,period_s=3"), starting from `defaults`
// (whose shape is replaced). telenano::InputError on anything else.
BuiltinProfile parse_builtin_profile(const std::string& text, BuiltinProfile defaults);
const char* shape_name(BuiltinProfile::Shape shape);

// A force that depends on time only.
class ScriptedOperator final : public Operator {
 public:
  explicit ScriptedOperator(const BuiltinProfile& profile);
  // Samples (t_s strictly increasing), linearly interpolated, held constant
  // outside their span.
  ScriptedOperator(std::vector<double> t_s, std::vector<double> F_N);

  double force_N(double t_s, double x_m, double v_m_per_s) noexcept override;
  double force_at(double t_s) noexcept;
  // Last time at which the script changes (the profile's end, the last sample).
  double end_s() const noexcept;

 private:
  bool tabulated_;
  BuiltinProfile profile_;
  std::vector<double> t_s_, F_N_;
  std::size_t cursor_ = 0;  // last interval used (times mostly increase)
};

// Read a CSV operator script: a header row "t_s,F_N", then rows of two
// numbers with t_s strictly increasing. telenano::FileError naming the file
// and byte offset on any problem.
ScriptedOperator read_operator_csv(const std::string& path);

// The hand as a spring (and damper) to a cursor the user moves:
// F = clamp(k (cursor - x) - c v, +-max).
class SpringOperator final : public Operator {
 public:
  SpringOperator(double stiffness_N_per_m, double damping_N_s_per_m, double max_force_N);
  void set_cursor(double cursor_m) noexcept { cursor_m_ = cursor_m; }
  double cursor_m() const noexcept { return cursor_m_; }
  double force_N(double t_s, double x_m, double v_m_per_s) noexcept override;

 private:
  double k_, c_, max_;
  double cursor_m_ = 0;
};

}  // namespace telenano::haptics
