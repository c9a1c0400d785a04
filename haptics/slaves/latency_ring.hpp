// A slave's I/O figures as the status bar and the JSON report them
// (SlaveStatus: requests, io_rate_hz, latency p50/p99): the loop's tick
// writes, any thread reads while the loop runs. A fixed ring of the last
// kSize latencies [s] (4096 by default; the Nanonis slave keeps 16384), the I/O count and the loop time, all atomics: the writer neither
// allocates nor blocks; a reader may see a sample from the tick before
// (relaxed order is enough for figures that are medians of thousands).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace telenano::haptics {

template <std::size_t Size>
class LatencyRingOf {
 public:
  static constexpr std::size_t kSize = Size;

  // Loop thread (one writer): a latency [s] measured; `ios` I/Os done;
  // `dt_s` of loop time passed (the rate's denominator).
  void push(double latency_s) noexcept {
    const std::uint64_t n = samples_.load(std::memory_order_relaxed);
    ring_[n % kSize].store(latency_s, std::memory_order_relaxed);
    samples_.store(n + 1, std::memory_order_release);
  }
  void add_ios(std::uint64_t ios) noexcept { ios_.fetch_add(ios, std::memory_order_relaxed); }
  void add_time(double dt_s) noexcept {
    time_s_.store(time_s_.load(std::memory_order_relaxed) + dt_s, std::memory_order_release);
  }

  // Any thread.
  std::uint64_t ios() const noexcept { return ios_.load(std::memory_order_acquire); }
  double rate_hz() const noexcept {
    const double t = time_s_.load(std::memory_order_acquire);
    return t > 0 ? double(ios()) / t : 0.0;
  }
  // The median and the 99th percentile of the kept latencies [s] (0, 0: none).
  void quantiles(double& p50_s, double& p99_s) const {
    const std::size_t n = std::size_t(std::min<std::uint64_t>(samples_.load(std::memory_order_acquire), kSize));
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = ring_[i].load(std::memory_order_relaxed);
    p50_s = p99_s = 0;
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    p50_s = v[v.size() / 2];
    p99_s = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * double(v.size() - 1) + 0.5))];
  }

 private:
  std::array<std::atomic<double>, kSize> ring_{};
  std::atomic<std::uint64_t> samples_{0}, ios_{0};
  std::atomic<double> time_s_{0};
};

using LatencyRing = LatencyRingOf<4096>;

}  // namespace telenano::haptics
