#include "haptics/loop/loop_stats.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::haptics {

std::size_t LoopStats::bin_of(double value_s) noexcept {
  const auto it = std::upper_bound(kEdges_s.begin(), kEdges_s.end(), value_s);
  return it == kEdges_s.begin() ? 0 : static_cast<std::size_t>(it - kEdges_s.begin()) - 1;
}

void LoopStats::add_period_error(double error_s) noexcept {
  last_period_error_s = error_s;
  max_abs_period_error_s = std::max(max_abs_period_error_s, std::abs(error_s));
  ++period_error_histogram[bin_of(std::abs(error_s))];
}

void LoopStats::add_compute(double compute_s) noexcept {
  last_compute_s = compute_s;
  max_compute_s = std::max(max_compute_s, compute_s);
  total_compute_s += compute_s;
  ++compute_histogram[bin_of(compute_s)];
}

double LoopStats::histogram_quantile(const std::array<std::uint64_t, kBins>& h, double q) noexcept {
  std::uint64_t total = 0;
  for (auto c : h) total += c;
  if (total == 0) return 0.0;
  const double target = q * double(total);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    cumulative += h[i];
    if (double(cumulative) >= target && h[i] > 0) return i + 1 < kBins ? kEdges_s[i + 1] : kEdges_s[i];
  }
  return kEdges_s[kBins - 1];
}

}  // namespace telenano::haptics
