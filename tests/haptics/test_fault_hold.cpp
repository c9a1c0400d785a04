// Under a latched fault the stage holds where it was when the fault came:
// with the Nano Simulator's stage (closed-loop PI, Eq. 5.8 dynamics) the
// hold must be taken once, not re-taken from the moving stage every tick
// (that keeps the stage's momentum and its integrator's drive: it crept
// into the sample until the deflection saturated).
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/control/controllers.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/session/teleoperator.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/params/params.hpp"

using namespace telenano;
using namespace telenano::haptics;

TEST(FaultHold, LatchedWatchdogHoldsTheNanoSimulatorStage) {
  const physics::Params params = physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json");
  NanoSimulatorOptions sim;
  sim.initial_gap_m = 0.1e-6;
  NanoSimulatorSlave slave(params, sim);
  SpringOperator hand(500, 5, 18);
  LinearMotorParams motor;
  motor.position_resolution_m = 0;
  VirtualMasterDevice master(motor, &hand);
  ForceReflectingServoController frs(ForceServoGains{10, 0, 2, true}, LinearScaling{4e-3, 2e6});
  TeleopConfig config;
  Teleoperator teleop(master, slave, frs, config);
  teleop.set_spring_operator(&hand);
  FixedRateLoop loop(teleop, LoopConfig{1000, 5});
  // Press into contact (1 N on the finger: 0.5 uN on the tip) and stay there.
  hand.set_cursor(2e-3);
  loop.run_simulated(2000);
  ASSERT_TRUE(slave.truth().contact);
  // A stall trips the watchdog; the finger lets go meanwhile.
  loop.inject_stall(6e-3);
  loop.run_simulated(1);
  ASSERT_TRUE(teleop.safety().latched() & kFaultWatchdog);
  const double held_at = slave.stage_position_m();
  hand.set_cursor(0);
  loop.run_simulated(3000);
  ASSERT_TRUE(teleop.safety().latched() & kFaultWatchdog);
  // Three seconds later the stage is where the fault found it: within the
  // stage's own sensor noise and PI settling (20 nm pp noise, 10 nm LVDT steps).
  EXPECT_NEAR(slave.stage_position_m(), held_at, 30e-9);
  EXPECT_FALSE(teleop.last_record().fault & kFaultDeflectionSaturated);
}
