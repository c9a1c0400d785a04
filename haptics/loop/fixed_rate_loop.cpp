#include "haptics/loop/fixed_rate_loop.hpp"

#include "haptics/loop/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

FixedRateLoop::FixedRateLoop(LoopTarget& target, const LoopConfig& config) : target_(target), config_(config) {
  if (!(config.rate_hz >= kMinRateHz && config.rate_hz <= kMaxRateHz))
    throw InputError("loop rate " + json::format_number(config.rate_hz) + " Hz is outside [100, 10000] Hz");
  if (config.watchdog_periods < 1 || config.watchdog_periods > 1000)
    throw InputError("watchdog: " + std::to_string(config.watchdog_periods) + " periods is outside [1, 1000]");
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / config.rate_hz));
  stats_.rate_hz = config.rate_hz;
  stats_.period_s = double(period_ns_) * 1e-9;
}

FixedRateLoop::~FixedRateLoop() { stop(); }

std::int64_t FixedRateLoop::monotonic_ns(const FixedRateLoop&) {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::int64_t FixedRateLoop::simulated_ns(const FixedRateLoop& loop) { return loop.sim_now_ns_; }

// One tick with its accounting. Compute time is always measured on the real
// clock (it is a property of this machine); release, wake and finish times
// come from the loop's clock (`now_ns`), which on the simulated clock only
// moves by periods and injected stalls, so the tick sequence is deterministic.
std::int64_t FixedRateLoop::run_tick(std::int64_t release_ns, std::int64_t wake_ns,
                                     std::int64_t (*now_ns)(const FixedRateLoop&)) {
  const double period_s = stats_.period_s;
  TickContext ctx;
  ctx.index = next_index_++;
  ctx.t_s = double(wake_ns - start_ns_) * 1e-9;
  ctx.period_s = period_s;
  if (previous_wake_ns_ >= 0) {
    const double interval_s = double(wake_ns - previous_wake_ns_) * 1e-9;
    ctx.dt_s = interval_s;
    stats_.add_period_error(interval_s - period_s);
    if (timing_log_ && timing_log_->period_count < timing_log_->capacity)
      timing_log_->period_error_s[timing_log_->period_count++] = interval_s - period_s;
  } else {
    ctx.dt_s = period_s;
  }
  previous_wake_ns_ = wake_ns;
  // Watchdog: this wake is N periods late, or the previous tick ran N periods
  // past its release (an overrun the skipped releases would otherwise hide).
  const std::int64_t watchdog_ns = std::int64_t(config_.watchdog_periods) * period_ns_;
  ctx.watchdog_tripped = wake_ns - release_ns >= watchdog_ns || overrun_pending_;
  overrun_pending_ = false;
  if (ctx.watchdog_tripped) ++stats_.watchdog_trips;
  ctx.stats = &stats_;

  const std::int64_t compute_start = monotonic_ns(*this);
  target_.tick(ctx);
  const std::int64_t compute_end = monotonic_ns(*this);
  const double compute_s = double(compute_end - compute_start) * 1e-9;
  stats_.add_compute(compute_s);
  ++stats_.ticks;
  ticks_done_.store(stats_.ticks, std::memory_order_release);
  if (timing_log_ && timing_log_->compute_count < timing_log_->capacity)
    timing_log_->compute_s[timing_log_->compute_count++] = compute_s;

  // Deadline: the tick must end before the next release. After a miss the
  // missed releases are skipped, not run back to back.
  const std::int64_t finish_ns = now_ns(*this);
  if (!ctx.watchdog_tripped && finish_ns - release_ns >= watchdog_ns) overrun_pending_ = true;
  std::int64_t next = release_ns + period_ns_;
  if (finish_ns > next) {
    ++stats_.deadline_misses;
    while (next <= finish_ns) {
      next += period_ns_;
      ++stats_.skipped_periods;
    }
  }
  return next;
}

// ---- Simulated clock -------------------------------------------------------------

void FixedRateLoop::run_simulated(std::uint64_t ticks) {
  if (running()) throw InputError("loop: run_simulated() while the real-time thread runs");
  if (sim_release_ns_ < 0) {
    start_ns_ = 0;
    sim_release_ns_ = 0;
  }
  for (std::uint64_t i = 0; i < ticks; ++i) {
    // Wake at the release time, later by any injected stall; the tick itself
    // takes no simulated time.
    sim_now_ns_ = std::max(sim_now_ns_, sim_release_ns_) + pending_stall_ns_;
    pending_stall_ns_ = 0;
    sim_release_ns_ = run_tick(sim_release_ns_, sim_now_ns_, &FixedRateLoop::simulated_ns);
  }
}

// ---- Real time ---------------------------------------------------------------------

void FixedRateLoop::start() {
  if (running()) return;
  stop_requested_.store(false);
  thread_state_.store(0);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { thread_main(); });
  thread_state_.wait(0);  // until the thread has set its scheduling
}

void FixedRateLoop::stop() {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
}

void FixedRateLoop::thread_main() {
  // Scheduling: SCHED_FIFO when permitted, a plain thread otherwise.
  if (config_.request_fifo) {
    scheduling_ = request_fifo_scheduling(config_.fifo_priority);
  } else {
    scheduling_ = "SCHED_OTHER (SCHED_FIFO not requested)";
  }
  if (config_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config_.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    scheduling_ += err == 0 ? ", CPU " + std::to_string(config_.cpu)
                            : std::string(", not pinned (") + std::strerror(err) + ")";
  }
  thread_state_.store(1);
  thread_state_.notify_all();

  previous_wake_ns_ = -1;
  start_ns_ = monotonic_ns(*this) + period_ns_;
  std::int64_t release = start_ns_;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    timespec ts{static_cast<time_t>(release / 1000000000LL), static_cast<long>(release % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    release = run_tick(release, monotonic_ns(*this), &FixedRateLoop::monotonic_ns);
  }
  running_.store(false, std::memory_order_release);
}

}  // namespace telenano::haptics
