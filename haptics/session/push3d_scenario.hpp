// The 3-DOF tele-push scenario `push-3d` (issue 17, "A 3-DOF master"): the
// virtual 3-DOF master (three linear-motor arms, Sec. 4.2) with a scripted
// operator on each axis, the VI or FRS controller per axis, against the
// Nano Simulator's pushing model moved in x, y, z
// (haptics/slaves/push3d_slave.hpp). The operator lowers the tip onto the
// substrate (z) and then pushes a particle lying at 45 deg in the sample
// plane (x and y together), feeling the normal force on z and the in-plane
// force read from the torsional and bending signals on x, y.
// Runs on the simulated clock (deterministic, seeded) or in real time.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "haptics/control/axis_control.hpp"
#include "haptics/control/safety.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/loop_stats.hpp"
#include "haptics/session/teleoperator3d.hpp"
#include "haptics/slaves/push3d_slave.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

struct Push3dSetup {
  std::string name = "push-3d";
  std::string preset;            // parameter set (assets/params/<preset>.json)
  std::string preset_overrides;  // applied on top (documented in notes)
  ControllerKind controller = ControllerKind::ForceReflectingServo;
  std::array<double, 3> alpha_p{};  // x, y, z
  std::array<double, 3> alpha_f{};  // x, y, z (the in-plane force from the torsional signal, slave doc)
  VirtualImpedanceGains vi;
  ForceServoGains frs;
  // The scripted hand on x, y, z: force knots (t_s strictly increasing,
  // linear between, held after the last).
  std::array<std::vector<std::array<double, 2>>, 3> operators;
  Push3dSlaveConfig slave;          // params and seed: bind_params
  double duration_s = 0;            // the default run length (push3d_setup)
  LinearMotorParams master;         // every axis' arm
  SafetyConfig safety;
  std::vector<std::string> notes;   // departures, stated in the JSON
};

Push3dSetup push3d_setup();
// The set into the setup: the slave's parameters and noise seed, the slave
// force limit 10 V k_c S of the set (as the 1-DOF scenarios).
void bind_params(Push3dSetup& setup, const physics::Params& params, std::uint64_t seed);

std::vector<LinearScaling> push3d_scaling(const Push3dSetup& setup);
// Sec. 5.1.1's range rule for the lateral alpha_f (torsional_alpha_f with
// the slave's stiffnesses), reported beside the scenario's.
double push3d_range_rule_lateral_alpha_f(const Push3dSetup& setup, const Push3dSlave& slave);

// The parts of one 3-DOF tele-push, wired: the virtual 3-DOF master with
// the given hands (not owned; null: none), the slave, the controllers, the
// teleoperator and its loop, stepped on the simulated clock by the caller
// (the scenario tick by tick) or run in real time on the loop's thread (the
// app's mode).
class Push3dSession {
 public:
  // The setup after bind_params; InputError for a bad setup.
  Push3dSession(const Push3dSetup& setup, ControllerKind controller, const std::array<Operator*, 3>& hands,
                const LoopConfig& loop = {});
  void run_ticks(std::uint64_t n) { loop_->run_simulated(n); }
  // Or in real time on the loop's own thread (SCHED_FIFO when permitted,
  // the LoopConfig's watchdog): start() returns once it runs; stop() (or
  // the destructor) joins it. Meanwhile other threads touch only the
  // teleoperator's queues and snapshot buffer, and must not run_ticks().
  void start() { loop_->start(); }
  void stop() { loop_->stop(); }
  bool running() const noexcept { return loop_->running(); }
  double time_s() const noexcept { return loop_->simulated_time_s(); }
  double rate_hz() const noexcept { return rate_hz_; }
  Teleoperator3d& teleoperator() noexcept { return *teleop_; }
  const Push3dSlave& slave() const noexcept { return *slave_; }
  const Virtual3DofMaster& master() const noexcept { return *master_; }
  const AxesController& controller() const noexcept { return *controller_; }
  const std::vector<LinearScaling>& scaling() const noexcept { return scaling_; }
  const FixedRateLoop& loop() const noexcept { return *loop_; }

 private:
  double rate_hz_;
  std::vector<LinearScaling> scaling_;
  std::unique_ptr<Virtual3DofMaster> master_;
  std::unique_ptr<Push3dSlave> slave_;
  std::unique_ptr<AxesController> controller_;
  std::unique_ptr<Teleoperator3d> teleop_;
  std::unique_ptr<FixedRateLoop> loop_;
};

struct Push3dAxisSummary {
  double alpha_p = 0, alpha_f = 0;
  double force_ratio = 0;      // mean F_m / mean F_s over the steady window (= alpha_f ideally; NaN: none)
  double position_ratio = 0;   // mean x_s / mean x_m there (= alpha_p, FRS: K_p/(1 + K_p) alpha_p)
  double master_velocity_m_per_s = 0;  // mean master velocity there (the moving steady state's)
  double window_start_s = 0, window_end_s = 0;  // NaN: no steady window
  double max_F_m_N = 0;
};

struct Push3dSummary {
  double contact_time_s = 0;           // first tick with the tip on the substrate (NaN: never)
  double particle_contact_time_s = 0;  // first tick pushing the particle (NaN: never)
  double pushed_m = 0;                 // the particle's distance from its start at the end
  std::array<double, 2> particle_start_m{}, particle_end_m{};
  int pushes = 0;
  std::array<Push3dAxisSummary, 3> axes;
  std::vector<std::uint64_t> fault_ticks;  // per fault kind (safety.hpp)
};

struct Push3dRun {
  std::vector<Teleop3dRecord> records;
  Push3dSummary summary;
  LoopStats stats;
  std::string scheduling;
  std::uint64_t dropped_records = 0;
  std::vector<std::string> notes;
  double particle_radius_m = 0, tip_radius_m = 0;
  double range_rule_lateral_alpha_f = 0;
};

struct Push3dRunOptions {
  ControllerKind controller = ControllerKind::ForceReflectingServo;
  double duration_s = 0;  // (0, 600] s; the CLI defaults to the setup's
  double rate_hz = 1000;
  bool realtime = false;
  int watchdog_periods = LoopConfig{}.watchdog_periods;
  std::uint64_t seed = 1;
};

// The set already loaded (the setup's preset and overrides). InputError for
// bad options.
Push3dRun run_push3d(const Push3dSetup& setup, const physics::Params& params, const Push3dRunOptions& options);

// Steady windows: once every operator holds its last force (the latest
// start of a last constant stretch of the scripts), for each axis the
// longest stretch in contact (z: on the substrate; x, y: pushing the
// particle), without its first 30 % (the transient). Exposed for tests.
Push3dSummary summarize_push3d(const std::vector<Teleop3dRecord>& records, const Push3dSetup& setup,
                               const std::vector<LinearScaling>& scaling);

}  // namespace telenano::haptics
