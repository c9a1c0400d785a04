// Everything the desktop app needs for live teleoperation in one object: the
// master (virtual with a spring operator the mouse/keyboard moves, Comedi
// with fallback, or null), the slave (its own Nano Simulator, or one the
// caller opened: a rig, a Nanonis controller, a slave-serve across the link;
// docs/rig.md), the controller, the Teleoperator and the fixed-rate loop thread.
//
// Threads: start() runs the loop on its own thread. From the UI thread use
// only send() (commands, lock-free SPSC) and latest() (the newest snapshot,
// lock-free triple buffer); never touch the devices while it runs.
//
//   haptics::TeleopSession session(params, config);
//   session.start();                                   // scheduling() says how
//   session.send({LoopCommand::Kind::SetCursor, 2e-3}); // the operator's hand
//   TeleopSnapshot snap;
//   if (session.latest(snap)) draw(snap);              // every frame
//   session.stop();
#pragma once

#include <atomic>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "haptics/control/controllers.hpp"
#include "haptics/devices/comedi_device.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/master_device.hpp"
#include "haptics/devices/master_factory.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/session/teleoperator.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

struct SessionConfig {
  MasterKind master_kind = MasterKind::virtual_motor;
  LinearMotorParams master;
  ComediMasterConfig comedi;
  // The virtual operator: a spring from the cursor to the arm (and a damper).
  double spring_N_per_m = 500, spring_damping_N_s_per_m = 5, spring_max_force_N = 18;
  ControllerKind controller = ControllerKind::ForceReflectingServo;
  VirtualImpedanceGains vi;
  ForceServoGains frs{10, 0, 2, true};
  LinearScaling scaling{4e-3, 2e6};
  TeleopConfig teleop;
  LoopConfig loop;
  NanoSimulatorOptions slave;  // the session's own Nano Simulator (and the start gap, the preload)
  // Another slave (not owned; it outlives the session), opened by the
  // slave factory (haptics/slaves/slave_factory.hpp) or the link. Null: the
  // session builds its own Nano Simulator from `slave` (the default).
  SlaveDevice* device = nullptr;
  // With a device: approach it first to slave.initial_gap_m above the
  // surface (or to slave.preload_N), the soft limit from `limits`.
  std::optional<ApproachConfig> approach;
  SlaveSafetyLimits limits;
  // Set: the approach stops ("interrupted") when it turns true, and its
  // clock's time is stored here each tick (a UI's progress; another thread).
  const std::atomic<bool>* approach_stop = nullptr;
  std::atomic<double>* approach_time_s = nullptr;
  // Called with the teleoperator before the loop runs (a link slave watches its record).
  std::function<void(Teleoperator&)> attach;
};

class TeleopSession {
 public:
  // Throws telenano::InputError for bad parameters, and when the approach
  // of another slave fails (it blocks until the approach is done).
  TeleopSession(const physics::Params& params, const SessionConfig& config);
  ~TeleopSession();

  // The device opened, and why a fallback happened ("" when none).
  MasterKind master_kind() const { return master_kind_; }
  const std::string& device_message() const { return device_message_; }

  void start();
  void stop() { loop_->stop(); }
  bool running() const { return loop_->running(); }
  const std::string& scheduling() const { return loop_->scheduling(); }
  // Headless / tests: run ticks on the simulated clock in this thread.
  void run_simulated(std::uint64_t ticks) {
    begin();
    loop_->run_simulated(ticks);
  }

  // Every tick's log row goes to `queue` (not owned; null: none). Set it
  // before start(); its one consumer may be any thread (the app's recorder).
  void set_record_queue(RecordQueue* queue) noexcept { teleop_->set_record_queue(queue); }
  std::uint64_t dropped_records() const noexcept { return teleop_->dropped_records(); }
  // The slave the loop drives (its specs; status() from any thread).
  const SlaveDevice& slave() const { return *slave_; }
  // The approach done before the loop (with config.approach).
  const std::optional<ApproachResult>& approach() const { return approach_; }
  // Ticks run so far (any thread).
  std::uint64_t ticks_done() const noexcept { return loop_->ticks_done(); }
  double rate_hz() const noexcept { return loop_->config().rate_hz; }

  // UI thread: false when the queue is full (the command was dropped).
  bool send(const LoopCommand& command) { return teleop_->commands().push(command); }
  // UI thread: true and `out` = the newest snapshot if one was published
  // since the last call.
  bool latest(TeleopSnapshot& out) { return teleop_->snapshots().read(out); }

 private:
  void begin();
  std::unique_ptr<SpringOperator> hand_;
  std::unique_ptr<MasterDevice> master_;
  std::unique_ptr<NanoSimulatorSlave> own_slave_;
  SlaveDevice* slave_ = nullptr;
  std::optional<ApproachResult> approach_;
  bool begun_ = false;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Teleoperator> teleop_;
  std::unique_ptr<FixedRateLoop> loop_;
  MasterKind master_kind_ = MasterKind::virtual_motor;
  std::string device_message_;
};

}  // namespace telenano::haptics
