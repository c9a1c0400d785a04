// Wave variables (Niemeyer & Slotine, "Stable adaptive teleoperation",
// IEEE J. Oceanic Eng. 16(1), 1991; "Telemanipulation with time delays",
// Int. J. Robotics Research 23(9), 2004). At each end the power variables
// (flow x', effort F) become waves with the wave impedance b:
//     u = (b x' + F) / sqrt(2b)   forward (master -> slave)
//     v = (b x' - F) / sqrt(2b)   backward
// and x' F = (u^2 - v^2) / 2: whatever the delay, the channel stores the
// waves in flight and cannot generate energy (passive for any constant
// delay). Here the master port takes the controller's slave command rate
// x'_m = z_cmd' and returns F_r = b x'_m - sqrt(2b) v_m; the slave port is
// matched (Niemeyer & Slotine 2004, Sec. "Wave impedance matching"): a
// damper b in series with the environment force F_e, so that
//     x'_s = (sqrt(2b) u_s - F_e) / (2b),   v_s = -F_e / sqrt(2b):
// a free slave reflects no wave, and at rest F_r = F_e exactly.
//
// Position and loss (Niemeyer & Slotine 2004, "wave integrals"): each end
// sends the integral U = int u dt and the energy E = int u^2 dt of its wave,
// not samples, so a lost or stale datagram loses no position: the receiver
// rebuilds u so that its own integral follows the received one, but never
// spends more wave energy than it has received (energy-bounded
// reconstruction, which keeps the channel passive under loss and jitter).
// Position drift correction: the slave may also spend the energy its
// matching damper has dissipated to catch up what the bound held back, so
// the slave's position returns to the master's (z_s = z_cmd(t - T) minus
// the wave line's compliance, (1/2b) int_{t-2T}^{t} F_e, which vanishes
// when the force is released).
// Units: slave units (m, N); b = wave_impedance_slave_N_s_per_m(params).
#pragma once

#include "haptics/link/scheme.hpp"

namespace telenano::link {

// The receiving end of a wave integral.
class WaveReconstruction {
 public:
  // The newest received integral and energy.
  void receive(double integral, double energy_J) noexcept;
  // The wave for this tick: (received - used) / dt, cut to the energy
  // received but not used plus `reservoir_J` (which it draws down).
  double next(double dt_s, double* reservoir_J = nullptr) noexcept;
  double withheld() const noexcept { return received_ - used_; }  // integral not yet passed on
  double energy_used_J() const noexcept { return energy_used_; }

 private:
  double received_ = 0, energy_received_ = 0, used_ = 0, energy_used_ = 0;
};

class WaveMaster final : public MasterHalf {
 public:
  WaveMaster(const SchemeParams& params, const haptics::SlaveSpecs& slave);
  void receive(const SlaveStream& s) noexcept override;
  void step(double z_command_m, double dt_s, MasterStream& out) noexcept override;
  haptics::SlaveSample rendered() const noexcept override { return sample_with_force(force_N_); }

 private:
  double b_, root_2b_;
  WaveReconstruction v_;
  double z_previous_m_ = 0, integral_ = 0, energy_J_ = 0, force_N_ = 0;
  bool primed_ = false;
};

class WaveSlave final : public SlaveHalf {
 public:
  explicit WaveSlave(const SchemeParams& params);
  void begin(const haptics::SlaveSample& s) noexcept override;
  void receive(const MasterStream& m) noexcept override;
  double step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept override;
  double reservoir_J() const noexcept { return reservoir_J_; }

 private:
  double b_, root_2b_;
  WaveReconstruction u_;
  double z_m_ = 0, integral_ = 0, energy_J_ = 0, reservoir_J_ = 0;
};

}  // namespace telenano::link
