// TeleopSession: the app's entry point, driven like the UI would.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "haptics/session/teleop_session.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
physics::Params si() { return physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json"); }
}  // namespace

// The cursor pulls the virtual arm through the spring: the arm follows it
// (FRS in free space: the motor adds K_f F_m), and the snapshot says so.
TEST(Session, CursorMovesTheVirtualArm) {
  SessionConfig c;
  c.slave.initial_gap_m = 5e-6;  // far from the sample
  TeleopSession session(si(), c);
  EXPECT_EQ(session.master_kind(), MasterKind::virtual_motor);
  ASSERT_TRUE(session.send({LoopCommand::Kind::SetCursor, 1e-3}));
  session.run_simulated(3000);
  TeleopSnapshot snap;
  ASSERT_TRUE(session.latest(snap));
  EXPECT_EQ(snap.seq, 3000u);
  EXPECT_NEAR(snap.cursor_m, 1e-3, 1e-15);
  // The arm creeps toward the cursor with the time constant b_m / ((1 + K_f) k)
  // = 2194 / (3 * 500) = 1.46 s: after 3 s it is 1 - exp(-2.05) = 87 % there.
  EXPECT_NEAR(snap.master_x_m, 0.87e-3, 50e-6);
  EXPECT_NEAR(snap.master_F_N, 500 * (1e-3 - 0.87e-3), 0.05);
  EXPECT_NEAR(snap.alpha_p_master_x_m, 4e-3 * snap.master_x_m, 1e-18);
  EXPECT_EQ(snap.faults, 0u);
  EXPECT_FALSE(session.latest(snap));  // nothing new
}

TEST(Session, ComediFallsBackWithAMessage) {
  if (!comedi_device_nodes().empty()) GTEST_SKIP() << "a Comedi board is attached here";
  SessionConfig c;
  c.master_kind = MasterKind::comedi;
  TeleopSession session(si(), c);
  EXPECT_EQ(session.master_kind(), MasterKind::virtual_motor);
  EXPECT_FALSE(session.device_message().empty());
}

// The thread: snapshots arrive while it runs; stop() ends it.
TEST(Session, RealTimeThreadPublishes) {
  SessionConfig c;
  c.slave.initial_gap_m = 5e-6;
  TeleopSession session(si(), c);
  session.start();
  EXPECT_TRUE(session.running());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  TeleopSnapshot snap;
  EXPECT_TRUE(session.latest(snap));
  EXPECT_GT(snap.seq, 5u);
  EXPECT_GT(snap.loop.ticks, 5u);
  session.stop();
  EXPECT_FALSE(session.running());
}
