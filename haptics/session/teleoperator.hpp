// One tick of scaled bilateral teleoperation (Fig. 5.1): read the master and
// the slave, run the controller (VI or FRS), apply the safety rules, command
// both sides, let simulated devices advance, then log and publish.
//
// The Teleoperator is the loop's target (FixedRateLoop). Its inputs and
// outputs to other threads are lock-free: commands() (UI -> loop, SPSC),
// snapshots() (loop -> UI, triple buffer) and an optional record queue
// (loop -> writer, SPSC). Nothing in tick() allocates, logs or throws.
#pragma once

#include <cstdint>
#include <memory>

#include "haptics/control/controllers.hpp"
#include "haptics/control/safety.hpp"
#include "haptics/devices/master_device.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/spsc_queue.hpp"
#include "haptics/loop/triple_buffer.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::haptics {

using CommandQueue = SpscQueue<LoopCommand, 256>;
using RecordQueue = SpscQueue<TeleopRecord, 16384>;
using SnapshotBuffer = TripleBuffer<TeleopSnapshot>;

// A straight lateral scan of the tip (tactile mode, Sec. 6.7.2): from
// (x0, y0) at t_start_s with velocity (vx, vy) until t_end_s.
struct ScanPath {
  double x0_m = 0, y0_m = 0, vx_m_per_s = 0, vy_m_per_s = 0, t_start_s = 0, t_end_s = 0;
  bool enabled = false;
};

struct TeleopConfig {
  SafetyConfig safety;
  double velocity_cutoff_Hz = 30;  // low-pass on the differentiated positions
};

// Backward difference through a first-order low-pass.
class VelocityEstimator {
 public:
  explicit VelocityEstimator(double cutoff_Hz) : cutoff_Hz_(cutoff_Hz) {}
  double update(double x, double dt_s) noexcept;
  void reset(double x) noexcept { previous_ = x, v_ = 0, primed_ = true; }
  double value() const noexcept { return v_; }

 private:
  double cutoff_Hz_, previous_ = 0, v_ = 0;
  bool primed_ = false;
};

class Teleoperator final : public LoopTarget {
 public:
  Teleoperator(MasterDevice& master, SlaveDevice& slave, Controller& controller, const TeleopConfig& config);

  void tick(const TickContext& context) noexcept override;

  // Wiring, before the loop runs (none owned).
  void set_spring_operator(SpringOperator* hand) noexcept { spring_ = hand; }
  void set_record_queue(RecordQueue* queue) noexcept { records_ = queue; }
  void set_scan_path(const ScanPath& path) noexcept { scan_ = path; }

  CommandQueue& commands() noexcept { return *commands_; }
  SnapshotBuffer& snapshots() noexcept { return *snapshots_; }
  const SafetyMonitor& safety() const noexcept { return safety_; }
  const PassivityObserver& passivity() const noexcept { return passivity_; }
  const TeleopRecord& last_record() const noexcept { return record_; }
  std::uint64_t dropped_records() const noexcept { return dropped_records_; }

 private:
  void apply(const LoopCommand& command) noexcept;

  MasterDevice& master_;
  SlaveDevice& slave_;
  Controller& controller_;
  TeleopConfig config_;
  SafetyMonitor safety_;
  PassivityObserver passivity_;
  VelocityEstimator v_m_estimate_, v_s_estimate_, v_command_estimate_;
  std::unique_ptr<CommandQueue> commands_;
  std::unique_ptr<SnapshotBuffer> snapshots_;
  RecordQueue* records_ = nullptr;
  SpringOperator* spring_ = nullptr;
  ScanPath scan_;
  bool started_ = false, manual_xy_ = false, truth_started_ = false, holding_ = false;
  double truth_z0_ = 0;
  double x_m0_ = 0, z0_ = 0, tip_x_ = 0, tip_y_ = 0, damping_ = 0;
  std::uint64_t dropped_records_ = 0;
  TeleopRecord record_{};
};

}  // namespace telenano::haptics
