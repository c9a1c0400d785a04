// Safety of the teleoperation loop (issue 5, "Safety"):
//  - the motor command is saturated at the device maximum;
//  - the slave may not push deeper while its force is above a limit, and the
//    reflected force is clipped at that limit;
//  - watchdog: a tick overrun of N periods zeroes the master force and
//    latches a fault until reset;
//  - NaN or Inf in any signal zeroes the force and latches a fault;
//  - deflection saturation (+-10 V) stops an approach (Sec. 7.5.4): the
//    stage may retract but not go deeper until reset;
//  - a passivity observer (Hannaford-Ryu) sums the energy the teleoperator
//    network takes in; below -threshold it reports active behaviour and can
//    optionally add the damping that dissipates the excess.
// All of it runs inside the tick: noexcept, no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace telenano::haptics {

// Fault bits (the CSV "fault" column is their OR for the tick).
enum FaultBit : std::uint32_t {
  kFaultWatchdog = 1u << 0,               // latched
  kFaultNonFinite = 1u << 1,              // latched
  kFaultMotorSaturated = 1u << 2,         // this tick
  kFaultSlaveForceLimit = 1u << 3,        // this tick
  kFaultDeflectionSaturated = 1u << 4,    // latched: approach stopped
  kFaultPassivityActive = 1u << 5,        // this tick
  kFaultSlave = 1u << 6,                  // latched: the slave latched a fault of its own (docs/rig.md)
};
constexpr std::size_t kFaultKinds = 7;
// The loop's own faults (the in-process simulator never has a slave fault;
// the summaries list these always and "slave" only for a hardware slave).
constexpr std::size_t kLoopFaultKinds = 6;
constexpr std::uint32_t kFaultsZeroingForce = kFaultWatchdog | kFaultNonFinite | kFaultSlave;
// "watchdog", "non_finite", "motor_saturation", "slave_force_limit",
// "deflection_saturation", "passivity_active", "slave".
const char* fault_name(std::size_t bit_index);

struct SafetyConfig {
  double slave_force_limit_N = 2.64e-6;   // default: 10 V * k_c S for k_c = 8 N/m, S = 33 nm/V
  bool passivity_damping = false;
  double passivity_threshold_J = 1e-3;    // observed energy below -this: "active"
  double max_passivity_damping_N_s_per_m = 2000;
};

// Energy observer on the two-port between operator (F_m, v_m) and sample
// (F_s, v_s), the sample port weighted by the power scale alpha_f/alpha_p so
// that the ideal scaled teleoperator (Eq. 5.11) is lossless:
//   E(n) = E(n-1) + dt [F_m v_m - (alpha_f/alpha_p) F_s v_s].
class PassivityObserver {
 public:
  explicit PassivityObserver(const SafetyConfig& config) : config_(config) {}
  // Returns the damping [N s/m] to apply against v_m this tick (0 unless
  // damping is enabled and the observed energy is below zero); the energy it
  // dissipates is counted.
  double update(double F_m_N, double v_m, double F_s_N, double v_s, double alpha_p, double alpha_f, double dt_s) noexcept;
  double energy_J() const noexcept { return energy_J_; }
  bool active() const noexcept { return energy_J_ < -config_.passivity_threshold_J; }
  double dissipated_J() const noexcept { return dissipated_J_; }
  void reset() noexcept { energy_J_ = dissipated_J_ = 0; }
  void set_damping(bool on) noexcept { config_.passivity_damping = on; }

 private:
  SafetyConfig config_;
  double energy_J_ = 0, dissipated_J_ = 0;
};

class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyConfig& config) : config_(config) {}

  // Start a tick: clears this tick's events (latched faults stay).
  void begin_tick() noexcept { events_ = 0; }
  void latch(std::uint32_t bits) noexcept;
  void event(std::uint32_t bits) noexcept;
  // Clear the latched faults (the operator's reset).
  void reset() noexcept;

  // True when all n values are finite; latches kFaultNonFinite otherwise.
  bool check_finite(const double* values, std::size_t n) noexcept;
  // |force| <= max; kFaultMotorSaturated when it clips.
  double saturate_motor(double force_N, double max_force_N) noexcept;
  // The slave force the operator is shown, clipped at the limit.
  double clip_reflected(double F_s_N) const noexcept;
  // Limits a slave command (z grows toward the sample) given the current z,
  // the measured force and the deflection saturation: while F_s is above
  // the limit, no deeper than the z where the force would be back at the
  // limit (z_now - (F_s - limit)/k_c); no deeper than the stop point once the
  // deflection saturated (latched until reset).
  double limit_slave(double z_command_m, double z_now_m, double F_s_N, bool deflection_saturated,
                     double k_c_N_per_m) noexcept;

  bool force_zeroed() const noexcept { return (latched_ & kFaultsZeroingForce) != 0; }
  std::uint32_t latched() const noexcept { return latched_; }
  std::uint32_t tick_faults() const noexcept { return latched_ | events_; }
  // Ticks during which each fault was present (latched or event).
  const std::array<std::uint64_t, kFaultKinds>& counts() const noexcept { return counts_; }
  // Call once at the end of a tick to count it.
  void end_tick() noexcept;
  const SafetyConfig& config() const noexcept { return config_; }
  double approach_stop_z_m() const noexcept { return approach_stop_z_m_; }

 private:
  SafetyConfig config_;
  std::uint32_t latched_ = 0, events_ = 0;
  double approach_stop_z_m_ = 0;
  std::array<std::uint64_t, kFaultKinds> counts_{};
};

}  // namespace telenano::haptics
