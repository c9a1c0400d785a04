// The master's side of the socket link: `--slave net://HOST:PORT` (docs/network.md).
// A SlaveDevice the teleoperator drives like any other; behind it:
//  - set-up over TCP (control_channel.hpp): the hello, the session keys,
//    the session wanted (scheme, scaling, the simulator's options when the
//    slave is one) and the slave's specs and first state in return;
//  - the master end of the session (master_endpoint.hpp) in the loop's tick:
//    advance() takes the datagrams the link thread received, runs the
//    scheme's master half and hands the outgoing stream back, through
//    bounded lock-free queues (no I/O, no allocation in the tick);
//  - a link thread: seals and sends the stream (a heartbeat when the loop
//    sends nothing for a heartbeat period), receives, authenticates and
//    drops what is not fresh and authentic, and, when configured, runs the
//    link emulator on both directions (delay, jitter, loss; seeded).
// The slave runs in real time: specs().simulated is false, so the loop
// runs on the wall clock. A dead link (no slave datagram for 3 heartbeats)
// makes read() non-finite: the teleoperator latches the fault, zeroes the
// master's force and holds; the slave retreats on its side.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "haptics/link/control_channel.hpp"
#include "haptics/link/datagram.hpp"
#include "haptics/link/link_emulator.hpp"
#include "haptics/link/master_endpoint.hpp"
#include "haptics/loop/spsc_queue.hpp"
#include "haptics/slaves/latency_ring.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/core/json.hpp"

namespace telenano::link {

struct NetSlaveConfig {
  HostPort server;
  Key key;                          // the pre-shared key (loopback_key() without a key file)
  SchemeParams scheme;
  EmulatorConfig emulator;          // enabled(): emulate both directions here
  const LocalModel* model = nullptr;  // model-mediated (not owned)
  double heartbeat_s = 0.05;
  int dead_heartbeats = 3;
  double connect_timeout_s = 3;
  double force_limit_N = 0;         // the session's slave force limit (0: the slave's own)
  json::Value simulator;            // a simulated slave's options: scenario, preset, set, seed
  HostPort udp_via;                 // port > 0: send the stream through this relay instead (tests, NAT)
  // A procedure's slave (assemble): any fault the slave latched (it then
  // retreats) and a dead link make read()'s fault, so the procedure stops.
  // (Off for teleoperation: the loop fails safe on the rig's own 'device'
  // fault only, docs/network.md.)
  bool every_slave_fault = false;
};

class NetSlave final : public haptics::SlaveDevice {
 public:
  // Connects and sets the session up; telenano::InputError (one line) when it cannot.
  explicit NetSlave(const NetSlaveConfig& config);
  ~NetSlave() override;

  const haptics::SlaveSpecs& specs() const override { return specs_; }
  haptics::SlaveSample read() noexcept override;
  void command_z(double z_m) noexcept override { z_command_m_ = z_m; }
  void hold() noexcept override { z_command_m_ = master_->rendered().z_m; }
  void set_xy(double x_m, double y_m) noexcept override { master_->set_xy(x_m, y_m); }
  void advance(double t_s, double dt_s) noexcept override;
  haptics::SlaveTruth truth() const noexcept override { return master_->truth(); }
  double link_delay_s() const noexcept override { return master_->stats().age_s; }
  // Any thread, while the loop runs: kind "net", the slave's datagrams
  // received per second of loop time, the round trips' median and p99, a
  // dead link as link_lost (the status bar's figures).
  haptics::SlaveStatus status() const override;

  // The teleoperator's last row, passed to the slave for its record and observers (not owned).
  void watch_master(const haptics::TeleopRecord* record) noexcept { master_record_ = record; }
  // Ends the session (bye), stops the link thread and waits for the slave's summary; idempotent.
  void close() override;
  // Over TCP, while no loop runs: ask the slave to clear its latched faults.
  bool reset_faults();
  // Over TCP: the slave's sample height map as an image message (empty when none).
  std::string request_image();
  // Over TCP, from the thread that drives the slave: a question to the
  // served world (served_world.hpp) and its answer body; while it waits,
  // the slave is advanced each 1 ms tick on its last command (held), so
  // the stream, and both ends' dead-link rules, go on. telenano::InputError (one line)
  // when the slave refuses it or does not answer within `timeout_s`.
  std::string world_request(const json::Value& request, double timeout_s = 30.0);

  // Read after the loop stopped.
  const MasterEndpointStats& stats() const { return master_->stats(); }
  // The datagram counters (any thread).
  LinkCounters counters() const;
  const json::Value& setup_reply() const { return setup_reply_; }
  const json::Value& slave_summary() const { return summary_; }  // the slave's status at the end
  double clock_s() const noexcept;

 private:
  struct Inbound {
    Received datagram;
    double t_s;
  };
  struct Outbound {
    DatagramHeader header;
    MasterStream stream;
  };
  void link_main();

  NetSlaveConfig config_;
  ClientConnection connection_;
  haptics::SlaveSpecs specs_;
  std::unique_ptr<MasterEndpoint> master_;
  std::unique_ptr<UdpSocket> udp_;
  SocketAddress slave_udp_;
  std::unique_ptr<DatagramSender> sender_;
  std::unique_ptr<DatagramReceiver> receiver_;
  std::unique_ptr<LinkEmulator> to_slave_, to_master_;
  std::unique_ptr<haptics::SpscQueue<Inbound, 1024>> inbound_;
  std::unique_ptr<haptics::SpscQueue<Outbound, 1024>> outbound_;
  const haptics::TeleopRecord* master_record_ = nullptr;
  haptics::LatencyRing round_trips_;  // written by advance()
  std::uint64_t rtt_seen_ = 0, datagrams_seen_ = 0;  // loop thread
  std::atomic<bool> dead_{false};
  double z_command_m_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::thread link_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> inbound_overflow_{0}, outbound_overflow_{0};
  mutable std::mutex counters_mutex_;  // guards counters_copy_ (link thread -> any thread)
  LinkCounters counters_copy_;
  json::Value setup_reply_, summary_;
  bool closed_ = false;
};

}  // namespace telenano::link
