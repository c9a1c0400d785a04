// The fixed-rate loop: calls a target's tick() at a fixed rate (1 kHz by
// default, 100 Hz to 10 kHz), either
//  - in real time, on its own thread sleeping to absolute deadlines
//    (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME), SCHED_FIFO when the
//    system permits it and a plain thread otherwise (scheduling() says
//    which), or
//  - on a deterministic simulated clock, in the caller's thread, as fast as
//    it can (tests, faster-than-real-time scenario runs).
// Both share one accounting: period error, compute time, deadline misses
// (a tick that ends after the next release), skipped periods (no catch-up
// bursts after a miss), and the watchdog (a wake N or more periods late).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "haptics/loop/loop_stats.hpp"

namespace telenano::haptics {

struct TickContext {
  std::uint64_t index = 0;      // 0, 1, 2, ...
  double t_s = 0;               // wake time since the loop started [s]
  double dt_s = 0;              // time since the previous wake (the period on the first tick) [s]
  double period_s = 0;          // nominal period [s]
  bool watchdog_tripped = false;  // this wake came watchdog_periods or more periods late
  const LoopStats* stats = nullptr;  // the statistics so far (for the snapshot)
};

// What the loop drives. tick() runs on the loop thread: it must not allocate,
// do I/O, log, lock or throw.
class LoopTarget {
 public:
  virtual ~LoopTarget() = default;
  virtual void tick(const TickContext& context) noexcept = 0;
};

struct LoopConfig {
  double rate_hz = 1000;
  int watchdog_periods = 5;   // N of the watchdog
  bool request_fifo = true;   // try SCHED_FIFO for the real-time thread
  int fifo_priority = 80;
  int cpu = -1;               // >= 0: pin the real-time thread to this CPU
};

class FixedRateLoop {
 public:
  static constexpr double kMinRateHz = 100, kMaxRateHz = 10000;

  // telenano::InputError when the rate or watchdog is out of range.
  FixedRateLoop(LoopTarget& target, const LoopConfig& config);
  ~FixedRateLoop();
  FixedRateLoop(const FixedRateLoop&) = delete;
  FixedRateLoop& operator=(const FixedRateLoop&) = delete;

  // Real time. start() returns once the thread runs and knows its scheduling.
  void start();
  void stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  // E.g. "SCHED_FIFO priority 80" or "SCHED_OTHER (SCHED_FIFO not permitted: ...)".
  const std::string& scheduling() const noexcept { return scheduling_; }

  // Simulated clock: `ticks` ticks now, in this thread. Each tick wakes one
  // period after the previous release (plus any injected stall).
  void run_simulated(std::uint64_t ticks);
  // Simulated clock: the next wake comes `stall_s` late (as after a stall).
  void inject_stall(double stall_s) noexcept { pending_stall_ns_ += static_cast<std::int64_t>(stall_s * 1e9); }
  // Simulated clock: the running tick takes `compute_s` of simulated time
  // (call from inside tick(); a tick longer than a period misses its deadline).
  void consume_simulated_time(double compute_s) noexcept { sim_now_ns_ += static_cast<std::int64_t>(compute_s * 1e9); }
  double simulated_time_s() const noexcept { return double(sim_now_ns_) * 1e-9; }

  // Exact per-tick samples (optional; set before running).
  void set_timing_log(TimingLog* log) noexcept { timing_log_ = log; }
  // The statistics (read them when the loop is not running; during a run the
  // target sees them in TickContext::stats and publishes them).
  const LoopStats& stats() const noexcept { return stats_; }
  // Ticks run so far; safe to read from any thread while the loop runs.
  std::uint64_t ticks_done() const noexcept { return ticks_done_.load(std::memory_order_acquire); }
  const LoopConfig& config() const noexcept { return config_; }

 private:
  void thread_main();
  // The shared accounting around one tick; returns the next release time.
  std::int64_t run_tick(std::int64_t release_ns, std::int64_t wake_ns, std::int64_t (*now_ns)(const FixedRateLoop&));
  static std::int64_t monotonic_ns(const FixedRateLoop&);
  static std::int64_t simulated_ns(const FixedRateLoop&);

  LoopTarget& target_;
  LoopConfig config_;
  std::int64_t period_ns_;
  LoopStats stats_;
  TimingLog* timing_log_ = nullptr;
  std::int64_t start_ns_ = 0, previous_wake_ns_ = -1;
  std::uint64_t next_index_ = 0;
  bool overrun_pending_ = false;
  // Real-time thread.
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_requested_{false};
  std::atomic<std::uint64_t> ticks_done_{0};
  std::atomic<int> thread_state_{0};  // 0 starting, 1 running (scheduling_ set)
  std::string scheduling_;
  // Simulated clock.
  std::int64_t sim_now_ns_ = 0, sim_release_ns_ = -1, pending_stall_ns_ = 0;
};

}  // namespace telenano::haptics
