#include "haptics/link/tdpa.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::link {

void TdpaMaster::step(double z_command_m, double dt_s, MasterStream& out) noexcept {
  const double flow = primed_ && dt_s > 0 ? (z_command_m - z_previous_m_) / dt_s : 0.0;
  z_previous_m_ = z_command_m, primed_ = true;
  // Observer: the force the controller was shown, with the flow it answered.
  const double power = force_N_ * flow;
  if (power >= 0)
    energy_in_J_ += power * dt_s;
  else
    energy_out_J_ -= power * dt_s;
  // Controller: the next force, cut where it would hand the master more
  // energy (at the present flow) than the slave has put in.
  double force = last_.force_N;
  const double out_J = -force * flow * dt_s;
  if (out_J > 0) {
    const double allowed_J = std::max(0.0, last_.energy_in_J - energy_out_J_);
    if (out_J > allowed_J) force *= allowed_J / out_J;
  }
  force_N_ = force;
  out.z_command_m = z_command_m;
  out.energy_in_J = energy_in_J_;
}

void TdpaSlave::begin(const haptics::SlaveSample& s) noexcept {
  z_command_m_ = z_reference_m_ = z_moved_from_m_ = s.z_m;
  commanded_ = false;
}

void TdpaSlave::receive(const MasterStream& m) noexcept {
  z_command_m_ = m.z_command_m;
  master_energy_in_J_ = std::max(master_energy_in_J_, m.energy_in_J);
  commanded_ = true;
}

double TdpaSlave::step(const haptics::SlaveSample& measured, double, SlaveStream& out) noexcept {
  const double F = measured.force_N;
  // Observer: the last move, against the force the sample answers with now.
  const double work = F * (z_reference_m_ - z_moved_from_m_);
  if (work >= 0)
    energy_out_J_ += work;
  else
    energy_in_J_ -= work;
  z_moved_from_m_ = z_reference_m_;
  // Controller: toward the master's command as far as the energy allows.
  if (commanded_) {
    double dz = z_command_m_ - z_reference_m_;
    const double work_next = F * dz;
    if (work_next > 0) {
      const double allowed_J = std::max(0.0, master_energy_in_J_ - energy_out_J_);
      if (work_next > allowed_J) dz *= allowed_J / work_next;
    }
    z_reference_m_ += dz;
  }
  out.energy_in_J = energy_in_J_;
  return z_reference_m_;
}

void TdpaSlave::applied(double z_m) noexcept { z_reference_m_ = z_m; }

}  // namespace telenano::link
