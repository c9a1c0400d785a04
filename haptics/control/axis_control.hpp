// Scaling and the VI / FRS controllers per axis of an N-DOF master (issue 17,
// "A 3-DOF master"): each axis runs the 1-DOF controller of Sec. 5.4
// (controllers.hpp) with its own alpha_p and alpha_f, so each axis keeps the
// 1-DOF steady states (FRS with the arm of Eq. 5.7 at rest: F_m = alpha_f F_s;
// VI with K_v = 0: F_m/(alpha_f F_s) = 1 + 1/K_f, ERRATA 5.14).
//
// The lateral alpha_f from the torsional signal: Sec. 5.1.1's range rule
// (alpha_f = master force span / slave force span, Eq. 5.3) applied to each
// deflection channel. The normal channel spans V_sat S k_c, the torsional one
// V_sat S k_lateral (the same electronics; k_lateral the tip's stiffness
// across the beam, 1 / C_XX of Eq. 3.3's compliance), so the same master span
// gives alpha_f,lateral = alpha_f,normal k_c / k_lateral.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "haptics/control/controllers.hpp"

namespace telenano::haptics {

double torsional_alpha_f(double alpha_f_normal, double k_normal_N_per_m, double k_lateral_N_per_m);

class AxesController {
 public:
  // One controller of `kind` per entry of `per_axis` (InputError as the
  // 1-DOF controllers for bad gains or scaling).
  AxesController(ControllerKind kind, const VirtualImpedanceGains& vi, const ForceServoGains& frs,
                 const std::vector<LinearScaling>& per_axis);
  ControllerKind kind() const noexcept { return kind_; }
  std::size_t dof() const noexcept { return axes_.size(); }
  ControllerOutput step(std::size_t axis, const ControllerInput& in) noexcept { return axes_[axis]->step(in); }
  void reset(std::size_t axis, double x_m) noexcept { axes_[axis]->reset(x_m); }
  const LinearScaling& scaling(std::size_t axis) const noexcept { return axes_[axis]->scaling(); }
  void set_scaling(std::size_t axis, const LinearScaling& s) noexcept { axes_[axis]->set_scaling(s); }

 private:
  ControllerKind kind_;
  std::vector<std::unique_ptr<Controller>> axes_;
};

}  // namespace telenano::haptics
