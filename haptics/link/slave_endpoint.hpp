// The slave end of a link session, one call per slave loop tick (the
// server's loop, or the in-process link of the bench): the scheme's slave
// half between the master's datagrams and the slave device, under the
// slave's own safety, which holds whatever the master or the link do
// (docs/network.md "Safety"):
//  - the force limit, on the force the slave measures (not the one the
//    master was shown): the reference never goes deeper than where the
//    force would reach the limit on the cantilever's stiffness, and backs
//    off while it is above (haptics::SafetyMonitor's rule); a saturated
//    deflection stops the approach (latched);
//  - a dead link: once the first master datagram has arrived, none
//    authentic for `dead_heartbeats` heartbeat periods is a fault (before
//    the first, the set-up's `first_datagram_s`; the slave holds where it
//    is meanwhile): the reference holds where the fault
//    found the stage for `retreat_hold_s`, then ramps away from the sample
//    by `retreat_distance_m` at `retreat_speed_m_per_s`, and stays there,
//    latched until a new session (or the master's reset with the link up);
//    the device's own retreat() is called when it begins (a rig slave's
//    latches and ramps z away by its rig file's rules, docs/rig.md);
//  - a non-finite reading or command: the same retreat, latched;
//  - the references stay inside the stage's travel.
// tick() is noexcept and allocates nothing.
#pragma once

#include <cstdint>
#include <memory>

#include "haptics/control/safety.hpp"
#include "haptics/link/datagram.hpp"
#include "haptics/link/scheme.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::link {

// The slave's latched faults (SlaveStream::faults).
enum SlaveLinkFault : std::uint32_t {
  kLinkFaultDead = 1u << 0,          // no master datagram within dead_heartbeats heartbeats
  kLinkFaultNonFinite = 1u << 1,     // a NaN or Inf in the reading or the reference
  kLinkFaultDeflection = 1u << 2,    // the deflection saturated (approach stopped)
  kLinkFaultEnded = 1u << 3,         // the master ended the session (the tip withdrawn)
  kLinkFaultDevice = 1u << 4,        // the served slave latched a fault of its own (a rig: it retreats by its rules)
};
constexpr std::size_t kLinkFaultKinds = 5;
// "link_dead", "non_finite", "deflection_saturation", "ended", "device".
const char* link_fault_name(std::size_t bit_index);

struct SlaveSafetySettings {
  double force_limit_N = 2.64e-6;        // the slave's force limit [N]
  double heartbeat_s = 0.05;             // the link's heartbeat period [s]
  int dead_heartbeats = 3;               // a dead link after this many periods without a datagram
  double first_datagram_s = kFirstDatagramTimeout_s;  // ... or this long without the first one [s]
  double retreat_hold_s = 0.05;          // the retreat holds this long first [s]
  double retreat_distance_m = 1e-6;      // then moves z away from the sample by this [m]
  double retreat_speed_m_per_s = 20e-6;  // at this speed [m/s]
};

struct SlaveEndpointStats {
  std::uint64_t ticks = 0, force_limit_ticks = 0, master_datagrams = 0;
  double max_force_N = 0;             // largest measured force in the session [N]
  double rtt_s = -1, max_rtt_s = 0;   // newest and largest round trip seen (-1: none yet) [s]
  double retreat_started_s = -1;      // when the retreat began (-1: none)
};

class SlaveEndpoint {
 public:
  SlaveEndpoint(haptics::SlaveDevice& device, const SchemeParams& params, const SlaveSafetySettings& safety);

  // The session starts at t_s with the slave where it is.
  void begin(double t_s) noexcept;
  // An authentic, fresh master datagram received at t_s (stream or heartbeat).
  void receive(const Received& r, double t_s) noexcept;
  // One slave tick: reads the device, runs scheme and safety, commands the
  // device and lets it advance; fills the outgoing stream and its clocks.
  void tick(double t_s, double dt_s, SlaveStream& out, DatagramHeader& header) noexcept;
  // The master ended the session: withdraw (the same retreat, not a fault of the link).
  void end() noexcept {
    latch(kLinkFaultEnded);
    live_ = false;
  }
  // The master's reset: clears the latched faults while the link is up.
  void reset_faults() noexcept;

  std::uint32_t faults() const noexcept { return faults_; }
  bool retreating() const noexcept { return faults_ != 0; }
  const SlaveEndpointStats& stats() const noexcept { return stats_; }
  const MasterStream& master() const noexcept { return master_; }
  const SlaveStream& last_out() const noexcept { return out_; }
  double z_reference_m() const noexcept { return z_reference_m_; }
  const SchemeParams& params() const noexcept { return params_; }
  const SlaveSafetySettings& safety() const noexcept { return settings_; }
  // The newest state as observers see it.
  ObserverFrame frame(double t_s) const noexcept;
  // The slave's row of the session's recording (session_recorder.hpp) at
  // t_s: the master's side as its newest datagram said, the slave's as
  // measured (z from the session's start), the truth where a simulator
  // knows it, and how old the master's data is (link_delay_s).
  haptics::TeleopRecord record(double t_s) const noexcept;

 private:
  void latch(std::uint32_t bits) noexcept;

  haptics::SlaveDevice& device_;
  SchemeParams params_;
  SlaveSafetySettings settings_;
  std::unique_ptr<SlaveHalf> half_;
  haptics::SafetyMonitor safety_;
  MasterStream master_;
  SlaveStream out_;
  SlaveEndpointStats stats_;
  std::uint32_t faults_ = 0;
  bool live_ = false, heard_ = false;
  bool retreat_asked_ = false;  // this end asked the device for its retreat (its fault is then ours)
  double last_rx_s_ = 0, echo_s_ = -1, echo_rx_s_ = 0;
  double z_reference_m_ = 0, fault_z_m_ = 0, fault_t_s_ = -1, z_start_m_ = 0, stage_start_m_ = 0;
  double x_m_ = 0, y_m_ = 0;
};

}  // namespace telenano::link
