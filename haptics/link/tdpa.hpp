// Time-domain passivity across the link (Ryu, Artigas & Preusche, "A
// passive bilateral control scheme for a teleoperator with time-varying
// communication delay", Mechatronics 20(7), 2010 (IFAC 2007); Artigas,
// Ryu, Preusche & Hirzinger, "Network representation and passivity of
// delayed teleoperation systems", IROS 2011). The controller's signals
// cross as they are (position command forward, force back); the delayed
// channel is a two-port whose energy each end observes at its own port:
//   master port  P_M = F_r z_cmd'  (> 0: energy into the link, E_in^M; < 0: out, E_out^M)
//   slave port   P_S = F_s z_ref'  (> 0: energy out to the sample, E_out^S; < 0: in, E_in^S)
// Each end sends its E_in; the link is passive when what leaves it at
// one end never exceeds what entered at the other, delayed:
//   E_out^S(t) <= E_in^M(t - T_f),   E_out^M(t) <= E_in^S(t - T_b).
// The passivity controllers enforce it, for any delay, varying or not, and
// any loss (the energies are totals: a lost datagram loses nothing):
//  - slave, on the flow (an impedance-type port): the reference moves
//    toward the received command only as far as the energy allows; what is
//    held back is made up later when energy arrives (the position drift
//    compensation of Artigas et al., 2010);
//  - master, on the effort (a variable damper): the force rendered is cut
//    so that the energy it hands the master stays within what the slave
//    put in.
// The observers account the actual power each tick; the controllers act
// on the next (one tick late, as every sampled TDPA).
#pragma once

#include "haptics/link/scheme.hpp"

namespace telenano::link {

class TdpaMaster final : public MasterHalf {
 public:
  explicit TdpaMaster(const haptics::SlaveSpecs& slave) : MasterHalf(slave) {}
  void step(double z_command_m, double dt_s, MasterStream& out) noexcept override;
  haptics::SlaveSample rendered() const noexcept override { return sample_with_force(force_N_); }
  double energy_in_J() const noexcept { return energy_in_J_; }
  double energy_out_J() const noexcept { return energy_out_J_; }

 private:
  double z_previous_m_ = 0, force_N_ = 0, energy_in_J_ = 0, energy_out_J_ = 0;
  bool primed_ = false;
};

class TdpaSlave final : public SlaveHalf {
 public:
  void begin(const haptics::SlaveSample& s) noexcept override;
  void receive(const MasterStream& m) noexcept override;
  double step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept override;
  void applied(double z_m) noexcept override;
  double energy_in_J() const noexcept { return energy_in_J_; }
  double energy_out_J() const noexcept { return energy_out_J_; }

 private:
  double z_command_m_ = 0, z_reference_m_ = 0, z_moved_from_m_ = 0, master_energy_in_J_ = 0;
  double energy_in_J_ = 0, energy_out_J_ = 0;
  bool commanded_ = false;
};

}  // namespace telenano::link
