// The whole link in one process (docs/network.md "In-process link"): a
// SlaveDevice for the teleoperator that holds the master end, the link
// emulator both ways and the slave end around a real slave device, all on
// the master's clock, one slave tick per master tick. The datagrams are the
// real ones (wire.hpp, encoded and decoded) but not sealed: nothing crosses
// a process. It makes the schemes measurable deterministically and faster
// than real time (telenano bench link, the tests); the socket link
// (net_slave.hpp, slave_server.hpp) runs the same two ends.
#pragma once

#include <memory>

#include "haptics/link/link_emulator.hpp"
#include "haptics/link/master_endpoint.hpp"
#include "haptics/link/slave_endpoint.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::link {

// One tick as both ends saw it (the bench's and the tests' trace).
struct LinkedTick {
  double t_s = 0;
  double z_command_m = 0;      // the master's command (absolute, slave frame) [m]
  double z_reference_m = 0;    // what the slave applied [m]
  double stage_z_m = 0;        // the true stage position [m]
  double measured_force_N = 0; // the slave's reading [N]
  double true_force_N = 0;     // the simulator's truth [N]
  double rendered_force_N = 0; // what the controller was shown [N]
  double rtt_s = -1;           // the master's newest round trip [s]
  bool contact = false;
  std::uint32_t slave_faults = 0;
};
// Preallocated by the caller; filled without allocating (like TimingLog).
struct LinkedTrace {
  LinkedTick* ticks = nullptr;
  std::size_t capacity = 0, count = 0;
};

struct LinkedSlaveConfig {
  SchemeParams scheme;
  EmulatorConfig emulator;
  SlaveSafetySettings safety;
  const LocalModel* model = nullptr;  // model-mediated: the master's local model (not owned)
};

class LinkedSlave final : public haptics::SlaveDevice {
 public:
  // `remote` is the slave at the far end (not owned).
  LinkedSlave(haptics::SlaveDevice& remote, const LinkedSlaveConfig& config);

  const haptics::SlaveSpecs& specs() const override { return specs_; }
  haptics::SlaveSample read() noexcept override { return master_.rendered(); }
  void command_z(double z_m) noexcept override { z_command_m_ = z_m; }
  void hold() noexcept override { z_command_m_ = master_.rendered().z_m; }
  void set_xy(double x_m, double y_m) noexcept override { master_.set_xy(x_m, y_m); }
  void advance(double t_s, double dt_s) noexcept override;
  haptics::SlaveTruth truth() const noexcept override { return master_.truth(); }

  // The master's record to pass on (the teleoperator's last row; not owned).
  void watch_master(const haptics::TeleopRecord* record) noexcept { master_record_ = record; }
  void set_trace(LinkedTrace* trace) noexcept { trace_ = trace; }
  const MasterEndpoint& master_end() const noexcept { return master_; }
  const SlaveEndpoint& slave_end() const noexcept { return slave_; }
  haptics::SlaveDevice& remote() noexcept { return remote_; }
  // Bytes the sealed datagrams would have been, both directions together.
  std::uint64_t bytes_sent() const noexcept { return bytes_; }
  // Datagrams dropped as stale (reordered by the jitter), both directions.
  std::uint64_t stale() const noexcept { return stale_; }
  const LinkEmulator& forward() const noexcept { return to_slave_; }
  const LinkEmulator& backward() const noexcept { return to_master_; }

 private:
  void send(LinkEmulator& link, double t_s, DatagramHeader h, std::uint64_t& seq, const std::uint8_t* payload,
            std::size_t n) noexcept;
  // The next datagram due on `link` that is fresher than `newest`.
  bool take(LinkEmulator& link, double t_s, std::uint64_t& newest, Received& r) noexcept;

  haptics::SlaveDevice& remote_;
  haptics::SlaveSpecs specs_;
  MasterEndpoint master_;
  SlaveEndpoint slave_;
  LinkEmulator to_slave_, to_master_;
  const haptics::TeleopRecord* master_record_ = nullptr;
  LinkedTrace* trace_ = nullptr;
  double z_command_m_ = 0;
  std::uint64_t bytes_ = 0, seq_forward_ = 0, seq_backward_ = 0, newest_forward_ = 0, newest_backward_ = 0;
  std::uint64_t stale_ = 0;
};

}  // namespace telenano::link
