#include "haptics/control/safety.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::haptics {

const char* fault_name(std::size_t bit_index) {
  static const char* const names[kFaultKinds] = {"watchdog",          "non_finite",            "motor_saturation",
                                                 "slave_force_limit", "deflection_saturation", "passivity_active",
                                                 "slave"};
  return bit_index < kFaultKinds ? names[bit_index] : "?";
}

// ---- Passivity observer ---------------------------------------------------------

double PassivityObserver::update(double F_m, double v_m, double F_s, double v_s, double alpha_p, double alpha_f,
                                 double dt) noexcept {
  const double power_scale = alpha_p > 0 ? alpha_f / alpha_p : 0.0;
  const double power_in = F_m * v_m - power_scale * F_s * v_s;
  if (std::isfinite(power_in) && dt > 0) energy_J_ += dt * power_in;
  if (!config_.passivity_damping || energy_J_ >= 0 || !(dt > 0)) return 0.0;
  // Passivity controller: the damping that brings the energy back to zero this tick.
  const double v2 = v_m * v_m;
  if (!(v2 > 0)) return 0.0;
  const double damping = std::min(-energy_J_ / (dt * v2), config_.max_passivity_damping_N_s_per_m);
  energy_J_ += dt * damping * v2;
  dissipated_J_ += dt * damping * v2;
  return damping;
}

// ---- Safety monitor ----------------------------------------------------------------

void SafetyMonitor::latch(std::uint32_t bits) noexcept { latched_ |= bits; }
void SafetyMonitor::event(std::uint32_t bits) noexcept { events_ |= bits; }

void SafetyMonitor::reset() noexcept { latched_ = 0; }

bool SafetyMonitor::check_finite(const double* values, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(values[i])) {
      latch(kFaultNonFinite);
      return false;
    }
  return true;
}

double SafetyMonitor::saturate_motor(double force_N, double max_force_N) noexcept {
  if (std::abs(force_N) <= max_force_N) return force_N;
  event(kFaultMotorSaturated);
  return std::copysign(max_force_N, force_N);
}

double SafetyMonitor::clip_reflected(double F_s_N) const noexcept {
  return std::clamp(F_s_N, -config_.slave_force_limit_N, config_.slave_force_limit_N);
}

double SafetyMonitor::limit_slave(double z_command_m, double z_now_m, double F_s_N, bool deflection_saturated,
                                  double k_c_N_per_m) noexcept {
  if (deflection_saturated && !(latched_ & kFaultDeflectionSaturated)) {
    latch(kFaultDeflectionSaturated);
    approach_stop_z_m_ = z_now_m;
  }
  if (latched_ & kFaultDeflectionSaturated) z_command_m = std::min(z_command_m, approach_stop_z_m_);
  if (F_s_N > config_.slave_force_limit_N) {
    event(kFaultSlaveForceLimit);
    const double back_off = k_c_N_per_m > 0 ? (F_s_N - config_.slave_force_limit_N) / k_c_N_per_m : 0.0;
    z_command_m = std::min(z_command_m, z_now_m - back_off);
  }
  return z_command_m;
}

void SafetyMonitor::end_tick() noexcept {
  const std::uint32_t present = latched_ | events_;
  for (std::size_t i = 0; i < kFaultKinds; ++i)
    if (present & (1u << i)) ++counts_[i];
}

}  // namespace telenano::haptics
