#include "haptics/control/axis_control.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::haptics {

double torsional_alpha_f(double alpha_f_normal, double k_normal, double k_lateral) {
  if (!(alpha_f_normal > 0) || !(k_normal > 0) || !(k_lateral > 0) || !std::isfinite(alpha_f_normal * k_normal / k_lateral))
    throw InputError("scaling: the torsional alpha_f needs alpha_f > 0 and both stiffnesses > 0");
  return alpha_f_normal * k_normal / k_lateral;
}

AxesController::AxesController(ControllerKind kind, const VirtualImpedanceGains& vi, const ForceServoGains& frs,
                               const std::vector<LinearScaling>& per_axis)
    : kind_(kind) {
  if (per_axis.empty()) throw InputError("controller: no axis");
  for (const LinearScaling& s : per_axis) {
    if (kind == ControllerKind::VirtualImpedance)
      axes_.push_back(std::make_unique<VirtualImpedanceController>(vi, s));
    else
      axes_.push_back(std::make_unique<ForceReflectingServoController>(frs, s));
  }
}

}  // namespace telenano::haptics
