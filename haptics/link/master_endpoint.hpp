// The master end of a link session, one call per master loop tick (inside
// the slave device the controller drives: the socket link's NetSlave or
// the in-process LinkedSlave): the scheme's master half, the round trip
// from the echoed clocks, and the dead-link rule - once the first slave
// datagram has arrived, no authentic slave datagram for `dead_heartbeats`
// heartbeat periods and the rendered sample turns non-finite, which the
// teleoperator's safety latches as a fault (master force zero, the stage
// held; haptics/control/safety.hpp). Before the first datagram (it needs a
// round trip's share plus the slave loop's start, 100 ms more on an
// emulated 200 ms link) the set-up's timeout `first_datagram_s` applies,
// and the controller sees the slave's first state.
// Nothing here allocates after construction.
#pragma once

#include <cstdint>
#include <memory>

#include "haptics/link/datagram.hpp"
#include "haptics/link/scheme.hpp"
#include "haptics/session/teleop_snapshot.hpp"

namespace telenano::link {

struct MasterEndpointStats {
  std::uint64_t ticks = 0, slave_datagrams = 0, dead_ticks = 0;
  double rtt_s = -1, rtt_sum_s = 0, max_rtt_s = 0;  // newest (-1: none yet), sum, largest round trip [s]
  std::uint64_t rtt_count = 0;
  double age_s = 0;       // how old the slave data rendered this tick is: its one-way share (rtt/2) plus its wait [s]
  std::uint32_t slave_faults = 0;  // the slave's latched faults, as it last said
  std::uint32_t slave_faults_seen = 0;  // every fault the slave said it latched in the session
  double slave_fault_s = -1;       // when the master first heard one (-1: never) [s]
};

class MasterEndpoint {
 public:
  MasterEndpoint(const SchemeParams& params, const haptics::SlaveSpecs& slave, const LocalModel* model,
                 double heartbeat_s, int dead_heartbeats, double first_datagram_s = kFirstDatagramTimeout_s);

  // The session starts at t_s with the slave's first stream.
  void begin(const SlaveStream& first, double t_s) noexcept;
  // An authentic, fresh slave datagram received at t_s.
  void receive(const Received& r, double t_s) noexcept;
  // One master tick: the controller's z command (and lateral reference),
  // the master's own record for the slave's records and observers.
  void step(double t_s, double dt_s, double z_command_m, const haptics::TeleopRecord* master, MasterStream& out,
            DatagramHeader& header) noexcept;
  // The controller's view of the slave (non-finite while the link is dead).
  haptics::SlaveSample rendered() const noexcept;
  haptics::SlaveTruth truth() const noexcept { return half_->truth(); }
  bool dead() const noexcept { return dead_; }
  const MasterEndpointStats& stats() const noexcept { return stats_; }
  const SlaveStream& last() const noexcept { return half_->last(); }
  MasterHalf& half() noexcept { return *half_; }
  void set_xy(double x_m, double y_m) noexcept { x_m_ = x_m, y_m_ = y_m, xy_ = true; }

 private:
  std::unique_ptr<MasterHalf> half_;
  double heartbeat_s_;
  int dead_heartbeats_;
  double first_datagram_s_;
  bool heard_ = false;  // a slave datagram has arrived this session
  MasterEndpointStats stats_;
  bool dead_ = false, xy_ = false;
  double last_rx_s_ = 0, echo_s_ = -1, echo_rx_s_ = 0, x_m_ = 0, y_m_ = 0;
};

}  // namespace telenano::link
