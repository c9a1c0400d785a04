// What the teleoperation loop publishes each tick (a plain struct, copied
// whole through the triple buffer; the desktop app draws it) and the commands
// the UI sends back (through the SPSC queue). SI units throughout.
#pragma once

#include <cstdint>

#include "haptics/loop/loop_stats.hpp"

namespace telenano::haptics {

struct TeleopSnapshot {
  std::uint64_t seq = 0;     // tick index; 0 = nothing published yet
  double t_s = 0;            // loop time [s]
  // Master (positions relative to where teleoperation started).
  double master_x_m = 0;          // arm position [m]
  double master_F_N = 0;          // operator force [N]
  double master_tau_N = 0;        // motor force applied [N]
  double master_x_ref_m = 0;         // VI reference x_mr (FRS: x_m) [m]
  double cursor_m = 0;       // spring operator's cursor (virtual device) [m]
  // Slave.
  double slave_x_m = 0;          // z stage position relative to its start [m]
  double z_command_m = 0;    // stage input after safety limits (absolute) [m]
  double slave_F_N = 0;          // tip force from the deflection [N]
  double deflection_V = 0;
  double gap_m = 0;          // tip-sample separation (simulator truth) [m]
  double surface_height_m = 0;
  double tip_x_m = 0, tip_y_m = 0;
  bool contact = false;
  // Scaling and the ideal response (Eq. 5.11).
  double alpha_p = 0, alpha_f = 0;
  double alpha_p_master_x_m = 0;  // alpha_p x_m [m]
  double alpha_f_slave_F_N = 0;  // alpha_f F_s [N]
  // Safety.
  std::uint32_t faults = 0;          // bits of safety.hpp present this tick
  std::uint32_t latched_faults = 0;  // the latched ones (cleared by ResetFaults)
  double passivity_energy_J = 0;
  double passivity_damping_N_s_per_m = 0;
  // Loop timing.
  LoopStats loop;
};

struct LoopCommand {
  enum class Kind : std::uint8_t {
    ResetFaults,        // clear latched faults (and the approach stop)
    SetCursor,          // a = cursor position [m] of the spring operator
    SetTipXY,           // a, b = lateral tip position over the sample [m]
    SetScaling,         // a = alpha_p, b = alpha_f (both > 0)
    SetPassivityDamping,// a != 0: on
    Stop,               // the loop ends its session (the owner stops the thread)
  };
  Kind kind = Kind::ResetFaults;
  double a = 0, b = 0;
};

// One row of the scenario log (the CSV columns of issue 5, plus a few more).
struct TeleopRecord {
  double t_s, master_x_m, master_F_N, slave_x_m, slave_F_N, alpha_p_master_x_m, alpha_f_slave_F_N, master_tau_N;
  std::uint32_t fault;
  double master_x_ref_m, gap_m, deflection_V, surface_height_m, tip_x_m, compute_s;
  double stage_z_m;  // true stage position relative to its start (simulators) [m]
  bool contact;
  double tip_y_m;    // lateral tip position y (tip_x_m's partner) [m]
  // Across the network link: how old the other end's data used this tick
  // is (its one-way share of the round trip plus its wait; 0 in one process) [s].
  double link_delay_s;
};

}  // namespace telenano::haptics
