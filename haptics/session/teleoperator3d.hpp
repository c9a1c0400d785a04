// One tick of 3-DOF scaled teleoperation (issue 17, "A 3-DOF master"; thesis
// Ch. 8's future work): the N-DOF master (haptics/devices/multi_axis_master.hpp)
// against the 3-D pushing slave (haptics/slaves/push3d_slave.hpp), each axis
// through its own VI or FRS controller and scaling
// (haptics/control/axis_control.hpp). Axis order x, y, z (z toward the
// sample). The safety rules of the 1-DOF loop that apply per axis: non-finite
// inputs or outputs latch a fault (zero force, the slave held), motor
// commands clipped at the device maximum, the z stage limited by the slave
// force limit and the deflection saturation; the passivity observer is the
// 1-DOF loop's only (left out here).
//
// The Teleoperator3d is a FixedRateLoop target; tick() allocates, logs and
// throws nothing. UI -> loop: commands() (SPSC); loop -> UI: snapshots()
// (triple buffer); loop -> writer: an optional record queue.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "haptics/control/axis_control.hpp"
#include "haptics/control/safety.hpp"
#include "haptics/devices/multi_axis_master.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/spsc_queue.hpp"
#include "haptics/loop/triple_buffer.hpp"
#include "haptics/session/teleoperator.hpp"
#include "haptics/slaves/push3d_slave.hpp"

namespace telenano::haptics {

// One tick of the 3-DOF loop (the push-3d CSV's row). Arrays are x, y, z.
struct Teleop3dRecord {
  double t_s = 0;
  std::array<double, 3> master_x_m{}, master_F_N{}, master_tau_N{};  // master from its start; operator; motor
  std::array<double, 3> slave_x_m{}, slave_F_N{};                     // slave from its start; sensed force
  double normal_V = 0, lateral_V = 0;     // the two deflection channels
  double zeta_lateral_m = 0;              // the torsional deflection (model)
  double tip_height_m = 0;                // apex above the substrate (truth)
  double tip_x_m = 0, tip_y_m = 0;        // tip over the sample (truth)
  double particle_x_m = 0, particle_y_m = 0;  // particle centre on the sample (truth)
  double particle_angle_rad = 0;          // its turn in the push (theta)
  bool substrate_contact = false, particle_contact = false;
  bool particle_sliding = false, particle_rolling = false;  // the substrate / rolling contact slipping
  double compute_s = 0;
  std::uint32_t fault = 0;
};

struct Teleop3dSnapshot {
  std::uint64_t seq = 0;  // 0: nothing published yet
  Teleop3dRecord record;
  std::array<double, 3> alpha_p{}, alpha_f{};
  std::array<double, 3> cursor_m{};  // the spring operators' cursors
  double particle_radius_m = 0, tip_radius_m = 0;
  std::uint32_t latched_faults = 0;
  LoopStats loop;
};

struct Teleop3dCommand {
  enum class Kind : std::uint8_t { ResetFaults, SetCursor };
  Kind kind = Kind::ResetFaults;
  std::uint8_t axis = 0;  // SetCursor: 0 x, 1 y, 2 z
  double value = 0;       // SetCursor: the cursor [m]
};

using Teleop3dCommandQueue = SpscQueue<Teleop3dCommand, 256>;
using Teleop3dRecordQueue = SpscQueue<Teleop3dRecord, 16384>;
using Teleop3dSnapshotBuffer = TripleBuffer<Teleop3dSnapshot>;

class Teleoperator3d final : public LoopTarget {
 public:
  // InputError unless master and controller have 3 axes.
  Teleoperator3d(MultiAxisMaster& master, Push3dSlave& slave, AxesController& controller, const TeleopConfig& config);
  void tick(const TickContext& context) noexcept override;

  // Wiring before the loop runs (none owned; entries may be null).
  void set_spring_operators(const std::array<SpringOperator*, 3>& hands) noexcept { springs_ = hands; }
  void set_record_queue(Teleop3dRecordQueue* queue) noexcept { records_ = queue; }

  Teleop3dCommandQueue& commands() noexcept { return *commands_; }
  Teleop3dSnapshotBuffer& snapshots() noexcept { return *snapshots_; }
  const SafetyMonitor& safety() const noexcept { return safety_; }
  const Teleop3dRecord& last_record() const noexcept { return record_; }
  std::uint64_t dropped_records() const noexcept { return dropped_records_; }

 private:
  MultiAxisMaster& master_;
  Push3dSlave& slave_;
  AxesController& controller_;
  TeleopConfig config_;
  SafetyMonitor safety_;
  std::array<VelocityEstimator, 3> v_m_, v_s_;
  std::array<SpringOperator*, 3> springs_{};
  std::unique_ptr<Teleop3dCommandQueue> commands_;
  std::unique_ptr<Teleop3dSnapshotBuffer> snapshots_;
  Teleop3dRecordQueue* records_ = nullptr;
  bool started_ = false, holding_ = false;
  std::array<double, 3> x_m0_{}, x_s0_{}, hold_{};
  std::uint64_t dropped_records_ = 0;
  Teleop3dRecord record_{};
};

}  // namespace telenano::haptics
