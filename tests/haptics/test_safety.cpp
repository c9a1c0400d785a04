// Every fault path of the teleoperation loop (issue 5, "Safety"), driven on
// the simulated clock with the virtual device and test doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "doubles.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/session/teleoperator.hpp"

using namespace telenano;
using namespace telenano::haptics;
using telenano::haptics::testing::LagMaster;
using telenano::haptics::testing::SpringSlave;

namespace {
struct Hand final : Operator {
  double F = 0;
  double force_N(double, double, double) noexcept override { return F; }
};

// The FRS of Sec. 6.7.1 on the virtual linear-motor master and a spring slave.
struct Rig {
  Hand hand;
  LinearMotorParams params;
  VirtualMasterDevice master{params, &hand};
  SpringSlave slave{2e-3, 8.0, 0.0, 100e-9};  // wall 100 nm ahead, k_c = 8 N/m, rigid sample
  ForceReflectingServoController frs{ForceServoGains{10, 0, 2}, LinearScaling{4e-3, 2e6}};
  TeleopConfig config;
  std::unique_ptr<Teleoperator> teleop;
  std::unique_ptr<FixedRateLoop> loop;
  explicit Rig(const SafetyConfig& safety = {}) {
    config.safety = safety;
    teleop = std::make_unique<Teleoperator>(master, slave, frs, config);
    loop = std::make_unique<FixedRateLoop>(*teleop, LoopConfig{1000, 5});
  }
  std::uint32_t faults() const { return teleop->last_record().fault; }
};
}  // namespace

TEST(Safety, MotorCommandSaturatesAtDeviceMaximum) {
  Rig rig;
  rig.hand.F = 18;  // free space: tau_m = K_f F_m = 36 N > 18 N
  rig.loop->run_simulated(3);
  EXPECT_TRUE(rig.faults() & kFaultMotorSaturated);
  EXPECT_DOUBLE_EQ(rig.master.motor_force_N(), 18.0);
  EXPECT_GT(rig.teleop->safety().counts()[2], 0u);
  rig.hand.F = 1;  // 2 N: within range, the event clears
  rig.loop->run_simulated(3);
  EXPECT_FALSE(rig.faults() & kFaultMotorSaturated);
}

// Above the slave force limit the stage goes no deeper and the operator is
// shown the limit, not more.
TEST(Safety, SlaveForceLimitStopsPushingDeeper) {
  SafetyConfig safety;
  safety.slave_force_limit_N = 0.5e-6;
  Rig rig(safety);
  rig.hand.F = 3;  // asks for 1.5 uN
  rig.loop->run_simulated(3000);
  EXPECT_GT(rig.teleop->safety().counts()[3], 0u);
  const SlaveSample s = rig.slave.read();
  // Held at the limit: the stage backs off to where F_s = limit (within the
  // 10 mV deflection the chatter around it is worth, 2.6 nN).
  EXPECT_NEAR(s.force_N, 0.5e-6, 3e-9);
  EXPECT_LE(rig.slave.last_command(), rig.slave.z() + 1e-12);
}

// Watchdog: a stall of N periods zeroes the force and latches until reset.
TEST(Safety, WatchdogZeroesForceAndLatchesUntilReset) {
  Rig rig;
  rig.hand.F = 2;
  rig.loop->run_simulated(50);
  EXPECT_NE(rig.master.motor_force_N(), 0.0);
  rig.loop->inject_stall(5e-3);
  rig.loop->run_simulated(1);
  EXPECT_TRUE(rig.faults() & kFaultWatchdog);
  EXPECT_EQ(rig.master.motor_force_N(), 0.0);
  EXPECT_TRUE(rig.slave.held());
  rig.loop->run_simulated(100);  // still latched, still no force
  EXPECT_TRUE(rig.teleop->safety().latched() & kFaultWatchdog);
  EXPECT_EQ(rig.master.motor_force_N(), 0.0);
  TeleopSnapshot snap;
  ASSERT_TRUE(rig.teleop->snapshots().read(snap));
  EXPECT_TRUE(snap.latched_faults & kFaultWatchdog);
  EXPECT_EQ(snap.loop.watchdog_trips, 1u);
  ASSERT_TRUE(rig.teleop->commands().push({LoopCommand::Kind::ResetFaults}));
  rig.loop->run_simulated(2);
  EXPECT_FALSE(rig.teleop->safety().latched() & kFaultWatchdog);
  EXPECT_NE(rig.master.motor_force_N(), 0.0);
}

TEST(Safety, NonFiniteSlaveSignalZeroesForceAndLatches) {
  Rig rig;
  rig.hand.F = 2;
  rig.loop->run_simulated(20);
  rig.slave.poison(true);
  rig.loop->run_simulated(1);
  EXPECT_TRUE(rig.faults() & kFaultNonFinite);
  EXPECT_EQ(rig.master.motor_force_N(), 0.0);
  rig.slave.poison(false);
  rig.loop->run_simulated(10);
  EXPECT_TRUE(rig.faults() & kFaultNonFinite);  // latched
  EXPECT_EQ(rig.master.motor_force_N(), 0.0);
  rig.teleop->commands().push({LoopCommand::Kind::ResetFaults});
  rig.loop->run_simulated(2);
  EXPECT_FALSE(rig.faults() & kFaultNonFinite);
}

TEST(Safety, NonFiniteOperatorForceZeroesForce) {
  Rig rig;
  rig.hand.F = 2;
  rig.loop->run_simulated(20);
  rig.hand.F = std::numeric_limits<double>::infinity();
  rig.loop->run_simulated(2);
  EXPECT_TRUE(rig.teleop->safety().latched() & kFaultNonFinite);
  EXPECT_EQ(rig.master.motor_force_N(), 0.0);
  EXPECT_TRUE(std::isfinite(rig.master.true_position_m()));
}

// Deflection saturation (+-10 V) stops the approach (Sec. 7.5.4): the stage
// may retract but not go deeper until reset.
TEST(Safety, DeflectionSaturationStopsTheApproach) {
  SafetyConfig safety;
  safety.slave_force_limit_N = 1.0;  // out of the way: only the +-10 V rule acts
  Rig rig(safety);
  rig.hand.F = 8;  // asks for 4 uN > 10 V * k_c S = 2.64 uN
  rig.loop->run_simulated(3000);
  EXPECT_TRUE(rig.teleop->safety().latched() & kFaultDeflectionSaturated);
  const double stop = rig.teleop->safety().approach_stop_z_m();
  EXPECT_LE(rig.slave.last_command(), stop + 1e-15);
  EXPECT_NEAR(rig.slave.z(), stop, 2e-9);
  // Pulling back: the stage retracts.
  rig.hand.F = -2;
  rig.loop->run_simulated(3000);
  EXPECT_LT(rig.slave.z(), stop - 50e-9);
  EXPECT_TRUE(rig.teleop->safety().latched() & kFaultDeflectionSaturated);  // still latched
  rig.teleop->commands().push({LoopCommand::Kind::ResetFaults});
  rig.loop->run_simulated(1);
  EXPECT_FALSE(rig.teleop->safety().latched() & kFaultDeflectionSaturated);
}

// ---- Passivity observer --------------------------------------------------------

TEST(Passivity, IdealScaledExchangeIsLossless) {
  PassivityObserver po(SafetyConfig{});
  const double ap = 4e-3, af = 2e6, dt = 1e-3;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * dt, v_m = 1e-3 * std::cos(t), F_s = 1e-6 * std::sin(t);
    po.update(af * F_s, v_m, F_s, ap * v_m, ap, af, dt);  // F_m = af F_s, v_s = ap v_m (Eq. 5.11)
  }
  EXPECT_NEAR(po.energy_J(), 0.0, 1e-15);
  EXPECT_FALSE(po.active());
}

TEST(Passivity, ReportsAndDampsAnActiveNetwork) {
  SafetyConfig config;
  config.passivity_threshold_J = 1e-6;
  PassivityObserver watch(config);
  config.passivity_damping = true;
  PassivityObserver damp(config);
  // The network delivers energy to a damper-like sample while the operator
  // does no work: observed energy falls.
  const double dt = 1e-3;
  double damping = 0;
  for (int i = 0; i < 5000; ++i) {
    const double v = 1e-3 * std::sin(0.01 * i);  // v_s = 1e-3 v, F_s = 1e-2 v: 1e-5 W peak at the sample
    watch.update(0.0, v, 1e-2 * v, 1e-3 * v, 1e-3, 1e3, dt);
    damping = std::max(damping, damp.update(0.0, v, 1e-2 * v, 1e-3 * v, 1e-3, 1e3, dt));
  }
  EXPECT_TRUE(watch.active());
  EXPECT_LT(watch.energy_J(), -1e-6);
  EXPECT_FALSE(damp.active());
  EXPECT_GE(damp.energy_J(), -1e-12);
  EXPECT_GT(damp.dissipated_J(), 0.0);
  EXPECT_GT(damping, 0.0);
}

// In the loop: the observer's verdict is a fault bit; with damping on (a UI
// command) the master command gets the dissipating term.
TEST(Passivity, LoopReportsActiveAndDampsOnCommand) {
  // A master that shakes by itself (the "vibration of the haptic device" of
  // Sec. 5.4.5) pressing a damper-like slave.
  struct ShakingMaster final : MasterDevice {
    MasterSpecs s;
    double t = 0, x = 0, last_force = 0;
    ShakingMaster() { s.max_force_N = 18; s.min_position_m = -1; s.max_position_m = 1; }
    const MasterSpecs& specs() const override { return s; }
    MasterSample read() noexcept override { return {x, 0.0}; }
    void command_force(double f) noexcept override { last_force = f; }
    void command_position(double) noexcept override {}
    void zero_output() noexcept override { last_force = 0; }
    void advance(double, double dt) noexcept override { t += dt, x = 1e-3 * std::sin(2 * std::numbers::pi * 5 * t); }
    double motor_force_N() const noexcept override { return last_force; }
  } master;
  struct DamperSlave final : SlaveDevice {
    SlaveSpecs s;
    double z = 0, prev = 0, v = 0;
    DamperSlave() { s.z_min_m = -1, s.z_max_m = 1; }
    const SlaveSpecs& specs() const override { return s; }
    SlaveSample read() noexcept override { return {z, 0.0, 1.0 * v, false}; }  // F_s = c v_s, c = 1 N s/m
    void command_z(double c) noexcept override { z = c; }
    void hold() noexcept override {}
    void set_xy(double, double) noexcept override {}
    void advance(double, double dt) noexcept override { v = (z - prev) / dt, prev = z; }
  } slave;
  // K_p < 1: this slave follows its command within the tick.
  ForceReflectingServoController frs{ForceServoGains{0.5, 0, 2}, LinearScaling{1e-3, 1e3}};
  TeleopConfig config;
  config.safety.passivity_threshold_J = 1e-6;
  config.safety.slave_force_limit_N = 1e3;
  Teleoperator teleop(master, slave, frs, config);
  FixedRateLoop loop(teleop, LoopConfig{1000});
  loop.run_simulated(2000);
  EXPECT_TRUE(teleop.passivity().active());
  EXPECT_TRUE(teleop.last_record().fault & kFaultPassivityActive);
  teleop.commands().push({LoopCommand::Kind::ResetFaults});  // also restarts the observer
  teleop.commands().push({LoopCommand::Kind::SetPassivityDamping, 1.0});
  loop.run_simulated(2000);
  EXPECT_FALSE(teleop.passivity().active());
  EXPECT_GT(teleop.passivity().dissipated_J(), 0.0);
  TeleopSnapshot snap;
  ASSERT_TRUE(teleop.snapshots().read(snap));
  EXPECT_GE(snap.passivity_energy_J, -1e-6);
}
