#include "haptics/control/controllers.hpp"

#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

const char* controller_name(ControllerKind kind) {
  return kind == ControllerKind::VirtualImpedance ? "vi" : "frs";
}

namespace {
void check_scaling(const LinearScaling& s) {
  if (!(s.alpha_p > 0) || !(s.alpha_f > 0) || !std::isfinite(s.alpha_p) || !std::isfinite(s.alpha_f))
    throw InputError("scaling: alpha_p and alpha_f must be > 0 (Eq. 5.11)");
}
// The force-error drive shared by both controllers (tau_m of Eq. 5.15).
double drive(double K_f, const LinearScaling& s, double F_m, double F_s) {
  return K_f * F_m - (1.0 + K_f) * s.alpha_f * F_s;
}
}  // namespace

// ---- Virtual Impedance (Eq. 5.12) -------------------------------------------

VirtualImpedanceController::VirtualImpedanceController(const VirtualImpedanceGains& g, const LinearScaling& s)
    : Controller(s), gains_(g) {
  check_scaling(s);
  if (!(g.M_v_kg >= 0) || !(g.B_v_N_s_per_m >= 0) || !(g.K_v_N_per_m >= 0) || !(g.K_f >= 0))
    throw InputError("VI: M_v, B_v, K_v and K_f must be >= 0");
  if (g.M_v_kg == 0 && g.B_v_N_s_per_m == 0 && g.K_v_N_per_m == 0)
    throw InputError("VI: V(s) = 1/(M_v s^2 + B_v s + K_v) needs at least one of M_v, B_v, K_v > 0");
}

void VirtualImpedanceController::reset(double x_m) noexcept {
  x_mr_ = x_m;
  v_mr_ = 0;
}

ControllerOutput VirtualImpedanceController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.drive_N = drive(gains_.K_f, scaling_, in.master_F_N, in.slave_F_N) - in.damping_N_s_per_m * v_mr_;
  // M_v x'' + B_v x' + K_v x = u, backward Euler (stable for any dt and
  // any stiffness the force loop adds; exact steady state x = u / K_v).
  const double M = gains_.M_v_kg, B = gains_.B_v_N_s_per_m, K = gains_.K_v_N_per_m, h = in.dt_s;
  if (h > 0) {
    const double denom = M / h + B + K * h;
    v_mr_ = (M / h * v_mr_ + out.drive_N - K * x_mr_) / denom;
    x_mr_ += h * v_mr_;
  }
  out.master_position_mode = true;
  out.master_position_ref_m = x_mr_;
  out.slave_command_m = scaling_.alpha_p * x_mr_;  // x_sr = alpha_p x_mr
  return out;
}

// ---- Force-reflecting servo (Eq. 5.15) ----------------------------------------

ForceReflectingServoController::ForceReflectingServoController(const ForceServoGains& g, const LinearScaling& s)
    : Controller(s), gains_(g) {
  check_scaling(s);
  if (!(g.K_p > 0) || !(g.K_v_s >= 0) || !(g.K_f >= 0)) throw InputError("FRS: needs K_p > 0, K_v >= 0, K_f >= 0");
}

void ForceReflectingServoController::reset(double) noexcept {}

ControllerOutput ForceReflectingServoController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.drive_N = drive(gains_.K_f, scaling_, in.master_F_N, in.slave_F_N);
  out.master_position_mode = false;
  out.master_force_N = out.drive_N - in.damping_N_s_per_m * in.master_v_m_per_s;  // tau_m = -alpha_f f_s - K_f (alpha_f f_s - f_m)
  const double a = scaling_.alpha_p;
  const double damping = gains_.K_v_s * (a * in.master_v_m_per_s - in.slave_v_m_per_s);
  if (gains_.slave_at_fixed_point)
    out.slave_command_m = (gains_.K_p * a * in.master_x_m + damping) / (1.0 + gains_.K_p);  // 5.15 with x_s = tau_s
  else
    out.slave_command_m = damping + gains_.K_p * (a * in.master_x_m - in.slave_x_m);  // tau_s of 5.15
  return out;
}

// ---- Closed forms -------------------------------------------------------------

double vi_steady_force_ratio(const VirtualImpedanceGains& g, const LinearScaling& s, double K) {
  return g.K_v_N_per_m / (s.alpha_p * K * g.K_f) + s.alpha_f * (1.0 + 1.0 / g.K_f);  // ERRATA 5.14
}

double vi_steady_position_ratio(const LinearScaling& s) { return 1.0 / s.alpha_p; }  // 5.13

double frs_steady_force_ratio(const ForceServoGains& g, const LinearScaling& s, double k_c, double c) {
  return (1.0 + g.K_p) / (c * k_c * s.alpha_p * g.K_f * g.K_p) + s.alpha_f * (1.0 + 1.0 / g.K_f);  // 5.16
}

double frs_steady_position_ratio(const ForceServoGains& g, const LinearScaling& s) {
  return (1.0 + 1.0 / g.K_p) / s.alpha_p;  // 5.16
}

}  // namespace telenano::haptics
