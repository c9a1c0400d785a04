// The virtual 1-DOF master on screen (training mode): the arm on its track
// (it moves by itself: that is the force coming back), the operator's finger
// with the spring to the arm, and a force gauge with F_m and α_f·F_s.
// Input is the finger force, positive toward the sample (down):
//   drag on the widget   force proportional to the drag (released: 0)
//   mouse wheel          a held force, in steps
//   Up / Down keys       ramp the held force (W / S too); Space lets go
#pragma once

#include <imgui.h>

#include <string>

namespace telenano::app::gui {

// The master's side (positions and the force measured, no side prefix) and
// the slave force it feels, scaled (that one names its side).
struct MasterView {
  double position_m = 0;         // arm position x_m relative to the start [m]
  double cursor_m = 0;           // where the finger holds the spring [m]
  double operator_force_N = 0;   // F_m, the operator force measured [N]
  double alpha_f_slave_F_N = 0;  // α_f·F_s, the scaled slave force [N]
  double travel_m = 0.01;  // the arm's half travel (end stops) [m]
  bool contact = false;
};

class MasterWidget {
 public:
  // Draw at the cursor, `size` wide and tall; updates the finger force from
  // the mouse and keys (keys only when `keys` is true: no text field active).
  void draw(const MasterView& view, ImVec2 size, bool keys, ImFont* large_font);

  double finger_force_N() const { return held_N_ + drag_N_; }
  double held_force_N() const { return held_N_; }
  void set_held_force(double F_N) { held_N_ = F_N; }
  void release() { held_N_ = drag_N_ = 0; }
  bool dragging() const { return dragging_; }

  double newton_per_px = 0.01;   // drag gain: 100 px = 1 N
  double wheel_step_N = 0.1;
  double key_rate_N_per_s = 0.5;
  static constexpr double kSensorRange_N = 18;  // the force sensor's range (Sec. 5.1.1)
  double max_force_N = kSensorRange_N;
  ImVec4 rect() const { return rect_; }
  ImVec4 gauge_rect() const { return gauge_rect_; }

 private:
  double held_N_ = 0, drag_N_ = 0;
  double view_half_range_m_ = 0.5e-3;  // the track's scale follows the motion
  double gauge_range_N_ = 1.0;
  bool dragging_ = false;
  ImVec4 rect_{0, 0, 0, 0}, gauge_rect_{0, 0, 0, 0};
};

}  // namespace telenano::app::gui
