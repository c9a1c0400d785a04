// "No allocation inside a tick" (DESIGN.md): count operator new while the
// loop runs the whole teleoperation tick (controller, safety, passivity
// observer, virtual master, Nano Simulator with the MD table) on the
// simulated clock, and with the record queue and snapshots in use.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/session/push3d_scenario.hpp"
#include "haptics/session/teleoperator.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// Replacements for the whole test program; they only count while asked to.
// (GCC sees malloc/free behind new/delete once they are inlined here and
// warns of a mismatch that is the point of the replacement.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace telenano;
using namespace telenano::haptics;

TEST(NoAllocation, TeleoperationTicks) {
  const physics::Params params = physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json");
  NanoSimulatorOptions o;
  o.initial_gap_m = 50e-9;
  NanoSimulatorSlave slave(params, o);
  ScriptedOperator hand(parse_builtin_profile("sine,peak_N=2,start_s=0,period_s=1", {}));
  VirtualMasterDevice master(LinearMotorParams{}, &hand);
  ForceReflectingServoController frs(ForceServoGains{10, 0, 2, true}, LinearScaling{4e-3, 2e6});
  TeleopConfig config;
  config.safety.passivity_damping = true;
  Teleoperator teleop(master, slave, frs, config);
  auto records = std::make_unique<RecordQueue>();
  teleop.set_record_queue(records.get());
  FixedRateLoop loop(teleop, LoopConfig{1000});
  loop.run_simulated(10);  // warm up
  teleop.commands().push({LoopCommand::Kind::SetPassivityDamping, 1});
  g_allocations = 0;
  g_counting = true;
  loop.run_simulated(2000);  // approach, contact, pull-off, free flight
  TeleopSnapshot snap;
  teleop.snapshots().read(snap);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(loop.stats().ticks, 2000u);
  long contact_ticks = 0;
  for (TeleopRecord r; records->pop(r);) contact_ticks += r.contact;
  EXPECT_GT(contact_ticks, 0);  // the run did reach the MD contact path
}

// The 3-DOF tele-push (issue 17): approach, contact and a push of the
// particle (step_push, the probe, three arms, per-axis controllers) on the
// simulated clock, the record queue in use: no allocation in 6 s of ticks.
TEST(NoAllocation, ThreeDofPushTicks) {
  Push3dSetup setup = push3d_setup();
  const physics::Params params = physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-7.5.4.json",
                                                      physics::parse_overrides(setup.preset_overrides));
  bind_params(setup, params, 1);
  SpringOperator x(200, 5, 2), y(200, 5, 2), z(200, 5, 2);
  Push3dSession session(setup, ControllerKind::ForceReflectingServo, {&x, &y, &z});
  auto records = std::make_unique<Teleop3dRecordQueue>();
  session.teleoperator().set_record_queue(records.get());
  session.run_ticks(10);
  z.set_cursor(0.006), x.set_cursor(0.0085), y.set_cursor(0.0085);
  g_allocations = 0;
  g_counting = true;
  session.run_ticks(6000);
  for (Teleop3dRecord r; records->pop(r);) {
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(session.teleoperator().last_record().particle_contact);  // the push ran inside the count
}
