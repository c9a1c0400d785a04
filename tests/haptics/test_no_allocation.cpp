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
