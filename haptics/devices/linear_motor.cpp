#include "haptics/devices/linear_motor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "haptics/devices/param_fields.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {

// The arm's parameters, one row each (the file's keys are the struct's fields).
const std::vector<FieldRow<LinearMotorParams>>& linear_motor_rows() {
  using P = LinearMotorParams;
  static const std::vector<FieldRow<P>> rows = {
      {{"K_m_rad_per_s_per_V", "rad/(s V)", 1e-6, 1e6, "motor speed constant K_m (Table 4.1)"}, &P::K_m_rad_per_s_per_V},
      {{"K_p_m_per_rad", "m/rad", 1e-12, 1, "transmission K_p, motor angle to arm travel (Table 4.1)"}, &P::K_p_m_per_rad},
      {{"T_m_s", "s", 1e-6, 10, "motor time constant T_m (Table 4.1)"}, &P::T_m_s},
      {{"G_V_per_m", "V/m", 1e-3, 1e9, "position-loop gain G (Sec. 4.2)"}, &P::G_V_per_m},
      {{"amplifier_limit_V", "V", 1e-3, 1e5, "armature voltage saturation"}, &P::amplifier_limit_V},
      {{"force_constant_N_per_V", "N/V", 1e-6, 1e4, "force constant K_e (an assumption, docs/haptics.md)"},
       &P::force_constant_N_per_V},
      {{"coulomb_friction_N", "N", 0, 1e3, "Coulomb friction (Table 4.1 lists +-3.15 Nm; off by default)"},
       &P::coulomb_friction_N},
      {{"min_position_m", "m", -10, 10, "lower end of the travel (20 mm, Sec. 5.1.1)"}, &P::min_position_m},
      {{"max_position_m", "m", -10, 10, "upper end of the travel"}, &P::max_position_m},
      {{"position_resolution_m", "m", 0, 1, "position sensor step (0.004 cm, Sec. 5.1.1)"}, &P::position_resolution_m},
      {{"force_resolution_N", "N", 0, 100, "force sensor step (strain gauges, Sec. 5.1.1)"}, &P::force_resolution_N},
      {{"force_sensor_range_N", "N", 1e-6, 1e4, "force sensor range (+-18 N, Sec. 5.1.1)"}, &P::force_sensor_range_N},
      {{"max_substep_s", "s", 1e-7, 1e-2, "integration step inside advance()"}, &P::max_substep_s},
  };
  return rows;
}

}  // namespace

void validate(const LinearMotorParams& p) {
  check_fields(linear_motor_rows(), p, "linear motor");
  if (!(p.max_position_m > p.min_position_m))
    throw InputError("linear motor: max_position_m must be greater than min_position_m");
}

LinearMotorParams linear_motor_params_from_json(const json::Value& object, const std::string& source) {
  LinearMotorParams p;
  FieldReader r(object, source);
  r.numbers(linear_motor_rows(), p).boolean("end_stops", p.end_stops);
  r.finish();
  validate(p);
  return p;
}

json::Value to_json(const LinearMotorParams& p) {
  json::Value v;
  fields_to_json(linear_motor_rows(), p, v);
  v["end_stops"] = p.end_stops;
  return v;
}

std::vector<physics::NumberField> linear_motor_fields() { return fields_of(linear_motor_rows()); }

// ---- Eq. 4.5 ------------------------------------------------------------

PositionLoop position_loop(const LinearMotorParams& p) {
  PositionLoop loop;
  loop.a2_per_s2 = p.G_V_per_m * p.K_m_rad_per_s_per_V * p.K_p_m_per_rad / p.T_m_s;
  loop.b_per_s = 1.0 / p.T_m_s;
  return loop;
}

double PositionLoop::damping_ratio() const { return b_per_s / (2.0 * std::sqrt(a2_per_s2)); }

double PositionLoop::bandwidth_Hz() const {
  // |a^2 / (a^2 - w^2 + j b w)|^2 = 1/2  <=>  w^4 + (b^2 - 2a^2) w^2 - a^4 = 0.
  const double c = b_per_s * b_per_s - 2.0 * a2_per_s2;
  const double w2 = 0.5 * (-c + std::sqrt(c * c + 4.0 * a2_per_s2 * a2_per_s2));
  return std::sqrt(w2) / (2.0 * std::numbers::pi);
}

MasterSpecs linear_motor_specs(const LinearMotorParams& p, const std::string& name, bool simulated) {
  MasterSpecs s;
  s.name = name;
  s.min_position_m = p.min_position_m;
  s.max_position_m = p.max_position_m;
  s.max_force_N = p.max_force_N();
  s.force_sensor_range_N = p.force_sensor_range_N;
  s.bandwidth_Hz = position_loop(p).bandwidth_Hz();
  s.position_resolution_m = p.position_resolution_m;
  s.force_resolution_N = p.force_resolution_N;
  s.simulated = simulated;
  return s;
}

// ---- The virtual device ---------------------------------------------------

VirtualMasterDevice::VirtualMasterDevice(const LinearMotorParams& params, Operator* hand, double x0_m)
    : params_(params), hand_(hand), x_m_(x0_m) {
  validate(params_);
  mass_kg_ = params_.mass_kg();
  damping_N_s_per_m_ = params_.damping_N_s_per_m();
  specs_ = linear_motor_specs(params_, "linear-motor (virtual)", true);
  x_ref_m_ = x_m_;
}

double VirtualMasterDevice::quantize(double value, double step) const noexcept {
  return step > 0 ? std::round(value / step) * step : value;
}

MasterSample VirtualMasterDevice::read() noexcept {
  MasterSample s;
  s.position_m = quantize(x_m_, params_.position_resolution_m);
  const double range = params_.force_sensor_range_N;
  s.operator_force_N = std::isfinite(F_op_N_) ? quantize(std::clamp(F_op_N_, -range, range), params_.force_resolution_N) : F_op_N_;
  return s;
}

void VirtualMasterDevice::command_force(double force_N) noexcept {
  mode_ = Mode::Force;
  force_cmd_N_ = std::isfinite(force_N) ? force_N : 0.0;
}

void VirtualMasterDevice::command_position(double x_ref_m) noexcept {
  if (!std::isfinite(x_ref_m)) {
    zero_output();
    return;
  }
  mode_ = Mode::Position;
  x_ref_m_ = x_ref_m;
}

void VirtualMasterDevice::zero_output() noexcept {
  mode_ = Mode::Off;
  force_cmd_N_ = 0;
}

// The amplifier output for the current mode, saturated at +-limit (Eq. 4.5
// in position mode: E_a = G (x_ref - x)).
double VirtualMasterDevice::armature_voltage(double x) const noexcept {
  double volts = 0;
  if (mode_ == Mode::Force) volts = force_cmd_N_ / params_.force_constant_N_per_V;
  if (mode_ == Mode::Position) volts = params_.G_V_per_m * (x_ref_m_ - x);
  return std::clamp(volts, -params_.amplifier_limit_V, params_.amplifier_limit_V);
}

void VirtualMasterDevice::advance(double t_s, double dt_s) noexcept {
  if (!(dt_s > 0)) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s / params_.max_substep_s - 1e-9)));
  const double h = dt_s / steps;
  const double tau_s = mass_kg_ / damping_N_s_per_m_;  // = T_m
  const double decay = std::exp(-h / tau_s);
  const double friction = params_.coulomb_friction_N;
  for (int i = 0; i < steps; ++i) {
    // A non-finite hand force is reported as such (the safety layer faults
    // on it) but never integrated.
    F_op_N_ = hand_ ? hand_->force_N(t_s + i * h, x_m_, v_m_per_s_) : 0.0;
    const double F_op = std::isfinite(F_op_N_) ? F_op_N_ : 0.0;
    motor_force_N_ = params_.force_constant_N_per_V * armature_voltage(x_m_);
    double f = motor_force_N_ + F_op;
    // Coulomb friction: sticks while the drive is below it, opposes motion.
    if (friction > 0) {
      if (v_m_per_s_ == 0 && std::abs(f) <= friction) continue;
      const double direction = v_m_per_s_ != 0 ? v_m_per_s_ : f;
      f -= std::copysign(friction, direction);
    }
    // Mass-damper m x'' + b x' = f, exact over the sub-step for constant f.
    const double v_inf = f / damping_N_s_per_m_;
    const double v0 = v_m_per_s_;
    x_m_ += v_inf * h + (v0 - v_inf) * tau_s * (1.0 - decay);
    v_m_per_s_ = v_inf + (v0 - v_inf) * decay;
    if (friction > 0 && v0 != 0 && (v_m_per_s_ > 0) != (v0 > 0)) v_m_per_s_ = 0;
    // End stops: the arm cannot leave its travel.
    if (params_.end_stops) {
      if (x_m_ > params_.max_position_m) {
        x_m_ = params_.max_position_m;
        v_m_per_s_ = std::min(v_m_per_s_, 0.0);
      } else if (x_m_ < params_.min_position_m) {
        x_m_ = params_.min_position_m;
        v_m_per_s_ = std::max(v_m_per_s_, 0.0);
      }
    }
  }
}

}  // namespace telenano::haptics
