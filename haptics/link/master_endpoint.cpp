#include "haptics/link/master_endpoint.hpp"

#include <algorithm>
#include <limits>

#include "haptics/link/slave_endpoint.hpp"

namespace telenano::link {

MasterEndpoint::MasterEndpoint(const SchemeParams& params, const haptics::SlaveSpecs& slave, const LocalModel* model,
                               double heartbeat_s, int dead_heartbeats, double first_datagram_s)
    : half_(make_master_half(params, slave, model)),
      heartbeat_s_(heartbeat_s),
      dead_heartbeats_(dead_heartbeats),
      first_datagram_s_(first_datagram_s) {}

void MasterEndpoint::begin(const SlaveStream& first, double t_s) noexcept {
  half_->begin(first);
  last_rx_s_ = echo_rx_s_ = t_s;
  dead_ = heard_ = false;
}

void MasterEndpoint::receive(const Received& r, double t_s) noexcept {
  last_rx_s_ = t_s;
  heard_ = true;
  echo_s_ = r.header.t_send_s, echo_rx_s_ = t_s;
  if (r.header.t_echo_s >= 0) {
    stats_.rtt_s = t_s - r.header.t_echo_s - r.header.hold_s;
    stats_.rtt_sum_s += stats_.rtt_s;
    ++stats_.rtt_count;
    stats_.max_rtt_s = std::max(stats_.max_rtt_s, stats_.rtt_s);
  }
  if (r.header.type != DatagramType::slave_stream) return;
  ++stats_.slave_datagrams;
  stats_.slave_faults = r.slave.faults;
  stats_.slave_faults_seen |= r.slave.faults;
  if (r.slave.faults && stats_.slave_fault_s < 0) stats_.slave_fault_s = t_s;
  half_->receive(r.slave);
}

void MasterEndpoint::step(double t_s, double dt_s, double z_command_m, const haptics::TeleopRecord* master,
                          MasterStream& out, DatagramHeader& header) noexcept {
  out = MasterStream{};
  half_->step(z_command_m, dt_s, out);
  if (xy_) out.x_m = x_m_, out.y_m = y_m_, out.flags |= kMasterFlagXY;
  if (master) {
    out.master_x_m = master->master_x_m;
    out.master_F_N = master->master_F_N;
    out.felt_F_N = master->alpha_f_slave_F_N;
  }
  dead_ = t_s - last_rx_s_ > (heard_ ? dead_heartbeats_ * heartbeat_s_ : first_datagram_s_);
  if (dead_) ++stats_.dead_ticks;
  stats_.age_s = std::max(0.0, stats_.rtt_s) / 2 + (t_s - last_rx_s_);
  ++stats_.ticks;
  header = DatagramHeader{};
  header.type = DatagramType::master_stream;
  header.t_send_s = t_s;
  header.t_echo_s = echo_s_;
  header.hold_s = echo_s_ >= 0 ? t_s - echo_rx_s_ : 0.0;
}

haptics::SlaveSample MasterEndpoint::rendered() const noexcept {
  haptics::SlaveSample s = half_->rendered();
  if (dead_) s.force_N = s.deflection_V = std::numeric_limits<double>::quiet_NaN();
  // The served rig latched a fault of its own and retreats by its rules:
  // the loop fails safe too (kFaultSlave). (The link's own faults at the
  // slave end the session or stay with the slave's retreat, as before.)
  s.fault = s.fault || (stats_.slave_faults & kLinkFaultDevice) != 0;
  return s;
}

}  // namespace telenano::link
