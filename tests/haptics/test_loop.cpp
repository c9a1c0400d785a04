// The fixed-rate loop, the snapshot triple buffer and the SPSC queue.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/loop/spsc_queue.hpp"
#include "haptics/loop/triple_buffer.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
struct Counter final : LoopTarget {
  std::vector<TickContext> seen;
  FixedRateLoop* loop = nullptr;
  std::uint64_t slow_tick = ~0ull;
  double slow_s = 0;
  void tick(const TickContext& c) noexcept override {
    if (seen.size() < seen.capacity()) seen.push_back(c);
    if (c.index == slow_tick && loop) loop->consume_simulated_time(slow_s);
  }
};
}  // namespace

TEST(Loop, RateLimits) {
  Counter target;
  EXPECT_THROW(FixedRateLoop(target, LoopConfig{50}), InputError);
  EXPECT_THROW(FixedRateLoop(target, LoopConfig{20000}), InputError);
  EXPECT_NO_THROW(FixedRateLoop(target, LoopConfig{100}));
  EXPECT_NO_THROW(FixedRateLoop(target, LoopConfig{10000}));
}

// The simulated clock is deterministic: every tick one period later, no jitter.
TEST(Loop, SimulatedClockIsExact) {
  Counter target;
  target.seen.reserve(100);
  FixedRateLoop loop(target, LoopConfig{1000});
  loop.run_simulated(100);
  ASSERT_EQ(target.seen.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(target.seen[i].index, i);
    EXPECT_NEAR(target.seen[i].t_s, i * 1e-3, 1e-12);
    EXPECT_NEAR(target.seen[i].dt_s, 1e-3, 1e-12);
    EXPECT_FALSE(target.seen[i].watchdog_tripped);
  }
  EXPECT_EQ(loop.stats().ticks, 100u);
  EXPECT_EQ(loop.stats().deadline_misses, 0u);
  EXPECT_EQ(loop.stats().max_abs_period_error_s, 0.0);
  EXPECT_EQ(loop.stats().period_error_histogram[0], 99u);
}

// A tick that takes 2.5 periods misses its deadline; the two releases it
// overlapped are skipped (no catch-up burst), and the loop stays on its grid.
TEST(Loop, OverrunMissesAndSkips) {
  Counter target;
  target.seen.reserve(20);
  FixedRateLoop loop(target, LoopConfig{1000, 5});
  target.loop = &loop;
  target.slow_tick = 3;
  target.slow_s = 2.5e-3;
  loop.run_simulated(10);
  EXPECT_EQ(loop.stats().deadline_misses, 1u);
  EXPECT_EQ(loop.stats().skipped_periods, 2u);
  EXPECT_NEAR(target.seen[4].t_s, 6e-3, 1e-12);  // tick 3 at 3 ms ran to 5.5 ms; next release 6 ms
  EXPECT_NEAR(loop.stats().max_abs_period_error_s, 2e-3, 1e-12);
  EXPECT_EQ(loop.stats().watchdog_trips, 0u);
}

// Watchdog: an overrun of N periods trips it (on the next wake) ...
TEST(Loop, WatchdogOnTickOverrun) {
  Counter target;
  target.seen.reserve(20);
  FixedRateLoop loop(target, LoopConfig{1000, 5});
  target.loop = &loop;
  target.slow_tick = 2;
  target.slow_s = 5.2e-3;
  loop.run_simulated(6);
  EXPECT_TRUE(target.seen[3].watchdog_tripped);
  EXPECT_FALSE(target.seen[4].watchdog_tripped);
  EXPECT_EQ(loop.stats().watchdog_trips, 1u);
}

// ... and so does a wake that comes N periods late (a stalled thread).
TEST(Loop, WatchdogOnLateWake) {
  Counter target;
  target.seen.reserve(20);
  FixedRateLoop loop(target, LoopConfig{1000, 3});
  loop.run_simulated(2);
  loop.inject_stall(2.9e-3);  // under 3 periods: a miss but no trip
  loop.run_simulated(1);
  loop.inject_stall(3e-3);
  loop.run_simulated(2);
  EXPECT_FALSE(target.seen[2].watchdog_tripped);
  EXPECT_TRUE(target.seen[3].watchdog_tripped);
  EXPECT_FALSE(target.seen[4].watchdog_tripped);
  EXPECT_EQ(loop.stats().deadline_misses, 2u);
}

// Real time: a short run on the machine's clock. It says how it was
// scheduled; only loose counts are checked (the machine is shared).
TEST(Loop, RealTimeThreadRunsAndSaysHow) {
  Counter target;
  target.seen.reserve(10000);
  FixedRateLoop loop(target, LoopConfig{1000});
  loop.start();
  EXPECT_TRUE(loop.running());
  EXPECT_TRUE(loop.scheduling().rfind("SCHED_FIFO", 0) == 0 || loop.scheduling().rfind("SCHED_OTHER", 0) == 0)
      << loop.scheduling();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  loop.stop();
  EXPECT_FALSE(loop.running());
  const std::uint64_t n = loop.stats().ticks;
  EXPECT_GT(n, 30u);
  EXPECT_LT(n, 130u);
  EXPECT_EQ(target.seen.size(), n);
  for (std::size_t i = 1; i < target.seen.size(); ++i) EXPECT_GT(target.seen[i].t_s, target.seen[i - 1].t_s);
}

TEST(TripleBuffer, ReaderSeesNewestCompleteValue) {
  struct Pair {
    std::uint64_t a, b;
  };
  TripleBuffer<Pair> buffer;
  Pair out{};
  EXPECT_FALSE(buffer.read(out));
  buffer.publish({1, 1});
  buffer.publish({2, 2});
  ASSERT_TRUE(buffer.read(out));
  EXPECT_EQ(out.a, 2u);
  EXPECT_FALSE(buffer.read(out));  // nothing new
  // Two threads: the reader never sees a torn pair, and sequence numbers never go back.
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 3; i < 100000; ++i) buffer.publish({i, i});
    done = true;
  });
  std::uint64_t last = 2, reads = 0;
  auto check = [&] {
    ASSERT_EQ(out.a, out.b);
    ASSERT_GE(out.a, last);
    last = out.a;
    ++reads;
  };
  while (!done)
    if (buffer.read(out)) check();
  writer.join();
  if (buffer.read(out)) check();
  EXPECT_EQ(last, 99999u);
  EXPECT_GT(reads, 0u);
}

TEST(SpscQueue, FifoAcrossThreadsWithoutLoss) {
  SpscQueue<std::uint64_t, 64> q;
  EXPECT_EQ(q.capacity(), 63u);
  std::uint64_t v = 0;
  EXPECT_FALSE(q.pop(v));
  for (std::uint64_t i = 0; i < 63; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_FALSE(q.push(99));  // full
  for (std::uint64_t i = 0; i < 63; ++i) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, i);
  }
  const std::uint64_t n = 20000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < n;)
      if (q.push(i)) ++i;
  });
  std::uint64_t expected = 0;
  while (expected < n)
    if (q.pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  producer.join();
  EXPECT_TRUE(q.empty());
}
