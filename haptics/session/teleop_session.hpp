// Everything the desktop app needs for live teleoperation in one object: the
// master (virtual with a spring operator the mouse/keyboard moves, Comedi
// with fallback, or null), the Nano Simulator slave, the controller, the
// Teleoperator and the fixed-rate loop thread.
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

#include <memory>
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
  NanoSimulatorOptions slave;
};

class TeleopSession {
 public:
  // Throws telenano::InputError for bad parameters.
  TeleopSession(const physics::Params& params, const SessionConfig& config);
  ~TeleopSession();

  // The device opened, and why a fallback happened ("" when none).
  MasterKind master_kind() const { return master_kind_; }
  const std::string& device_message() const { return device_message_; }

  void start() { loop_->start(); }
  void stop() { loop_->stop(); }
  bool running() const { return loop_->running(); }
  const std::string& scheduling() const { return loop_->scheduling(); }
  // Headless / tests: run ticks on the simulated clock in this thread.
  void run_simulated(std::uint64_t ticks) { loop_->run_simulated(ticks); }

  // Every tick's log row goes to `queue` (not owned; null: none). Set it
  // before start(); its one consumer may be any thread (the app's recorder).
  void set_record_queue(RecordQueue* queue) noexcept { teleop_->set_record_queue(queue); }
  std::uint64_t dropped_records() const noexcept { return teleop_->dropped_records(); }
  // Ticks run so far (any thread).
  std::uint64_t ticks_done() const noexcept { return loop_->ticks_done(); }
  double rate_hz() const noexcept { return loop_->config().rate_hz; }

  // UI thread: false when the queue is full (the command was dropped).
  bool send(const LoopCommand& command) { return teleop_->commands().push(command); }
  // UI thread: true and `out` = the newest snapshot if one was published
  // since the last call.
  bool latest(TeleopSnapshot& out) { return teleop_->snapshots().read(out); }

 private:
  std::unique_ptr<SpringOperator> hand_;
  std::unique_ptr<MasterDevice> master_;
  std::unique_ptr<NanoSimulatorSlave> slave_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Teleoperator> teleop_;
  std::unique_ptr<FixedRateLoop> loop_;
  MasterKind master_kind_ = MasterKind::virtual_motor;
  std::string device_message_;
};

}  // namespace telenano::haptics
