#include "haptics/link/wave.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::link {

void WaveReconstruction::receive(double integral, double energy_J) noexcept {
  // The energy only grows along a stream: an older datagram cannot lower it.
  if (energy_J >= energy_received_) received_ = integral, energy_received_ = energy_J;
}

double WaveReconstruction::next(double dt_s, double* reservoir_J) noexcept {
  if (!(dt_s > 0)) return 0.0;
  double w = (received_ - used_) / dt_s;
  const double budget = energy_received_ - energy_used_;
  const double need = w * w * dt_s;
  if (need > budget) {
    // Draw on the reservoir for what the received energy does not cover.
    const double extra = reservoir_J ? std::min(*reservoir_J, need - std::max(budget, 0.0)) : 0.0;
    const double allowed = std::max(budget, 0.0) + extra;
    if (reservoir_J) *reservoir_J -= extra;
    w = std::copysign(std::sqrt(allowed / dt_s), w);
  }
  used_ += w * dt_s;
  energy_used_ += w * w * dt_s;
  return w;
}

namespace {
double checked_impedance(const SchemeParams& p) {
  const double b = wave_impedance_slave_N_s_per_m(p);
  if (!(b > 0) || !std::isfinite(b)) throw InputError("wave: the wave impedance must be > 0");
  return b;
}
}  // namespace

WaveMaster::WaveMaster(const SchemeParams& p, const haptics::SlaveSpecs& slave)
    : MasterHalf(slave), b_(checked_impedance(p)), root_2b_(std::sqrt(2 * b_)) {}

void WaveMaster::receive(const SlaveStream& s) noexcept {
  last_ = s;
  v_.receive(s.wave_V, s.wave_E_J);
}

void WaveMaster::step(double z_command_m, double dt_s, MasterStream& out) noexcept {
  const double flow = primed_ && dt_s > 0 ? (z_command_m - z_previous_m_) / dt_s : 0.0;
  z_previous_m_ = z_command_m, primed_ = true;
  const double v = v_.next(dt_s);
  force_N_ = b_ * flow - root_2b_ * v;  // F_r = b x' - sqrt(2b) v
  const double u = root_2b_ * flow - v; // u = (b x' + F_r) / sqrt(2b)
  integral_ += u * dt_s;
  energy_J_ += u * u * dt_s;
  out.z_command_m = z_command_m;
  out.wave_U = integral_;
  out.wave_E_J = energy_J_;
}

WaveSlave::WaveSlave(const SchemeParams& p) : b_(checked_impedance(p)), root_2b_(std::sqrt(2 * b_)) {}

void WaveSlave::begin(const haptics::SlaveSample& s) noexcept { z_m_ = s.z_m; }

void WaveSlave::receive(const MasterStream& m) noexcept { u_.receive(m.wave_U, m.wave_E_J); }

double WaveSlave::step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept {
  const double F_e = measured.force_N;
  const double u = u_.next(dt_s, &reservoir_J_);
  const double flow = (root_2b_ * u - F_e) / (2 * b_);  // matched port
  // The matching damper's dissipation, in the waves' measure (u^2 dt = 2 x power x dt).
  reservoir_J_ += 2 * b_ * flow * flow * dt_s;
  z_m_ += flow * dt_s;
  const double v = -F_e / root_2b_;
  integral_ += v * dt_s;
  energy_J_ += v * v * dt_s;
  out.wave_V = integral_;
  out.wave_E_J = energy_J_;
  return z_m_;
}

}  // namespace telenano::link
