// Per-tick timing statistics of the fixed-rate loop, a plain struct that
// travels inside the snapshot: period jitter and compute-time histograms,
// deadline misses, skipped periods, watchdog trips.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace telenano::haptics {

struct LoopStats {
  // Histogram bin i holds values in [kEdges_s[i], kEdges_s[i+1]); the last bin is open.
  static constexpr std::size_t kBins = 16;
  static constexpr std::array<double, kBins> kEdges_s = {0,      1e-6,   2e-6,   5e-6,  10e-6, 20e-6, 50e-6, 100e-6,
                                                         200e-6, 500e-6, 1e-3,   2e-3,  5e-3,  10e-3, 20e-3, 50e-3};

  double rate_hz = 0;
  double period_s = 0;
  std::uint64_t ticks = 0;
  std::uint64_t deadline_misses = 0;   // ticks that finished after the next release time
  std::uint64_t skipped_periods = 0;   // releases dropped after a miss (no catch-up bursts)
  std::uint64_t watchdog_trips = 0;    // wakes N periods or more late
  double last_period_error_s = 0;      // (wake - previous wake) - period
  double max_abs_period_error_s = 0;
  double last_compute_s = 0;
  double max_compute_s = 0;
  double total_compute_s = 0;
  std::array<std::uint64_t, kBins> period_error_histogram{};  // |period error|
  std::array<std::uint64_t, kBins> compute_histogram{};

  static std::size_t bin_of(double value_s) noexcept;
  void add_period_error(double error_s) noexcept;
  void add_compute(double compute_s) noexcept;
  double mean_compute_s() const noexcept { return ticks ? total_compute_s / double(ticks) : 0.0; }
  // Upper bound of the quantile q from a histogram (the upper edge of the bin
  // where the cumulative count reaches q; the last bin reports its lower edge).
  static double histogram_quantile(const std::array<std::uint64_t, kBins>& histogram, double q) noexcept;
};

// Optional exact per-tick samples (preallocated by the caller, filled by the
// loop without allocating): for percentiles in benchmarks and summaries.
struct TimingLog {
  double* period_error_s = nullptr;  // signed (wake - previous wake) - period, from the 2nd tick
  double* compute_s = nullptr;
  std::size_t capacity = 0;
  std::size_t period_count = 0, compute_count = 0;
};

}  // namespace telenano::haptics
