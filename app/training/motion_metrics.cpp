#include "app/training/motion_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::training {

MotionMetrics motion_metrics(const std::vector<double>& t, const std::vector<double>& x, double h) {
  MotionMetrics m;
  const std::size_t n = std::min(t.size(), x.size());
  if (n < 2) return m;
  m.duration_s = t[n - 1] - t[0];
  for (std::size_t i = 1; i < n; ++i) m.path_length_m += std::abs(x[i] - x[i - 1]);
  if (!(m.path_length_m > 0) || !(h > 0) || m.duration_s < 4 * h) return m;
  // Resample at h by linear interpolation.
  std::vector<double> r;
  std::size_t j = 0;
  for (double tk = t[0]; tk <= t[n - 1] + 1e-12; tk += h) {
    while (j + 2 < n && t[j + 1] < tk) ++j;
    const double u = t[j + 1] > t[j] ? std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0) : 0.0;
    r.push_back(x[j] + u * (x[j + 1] - x[j]));
  }
  // The arm is at rest before and after the trace: two samples of each end
  // on either side, so that the third differences see the first and last
  // moves whole.
  r.insert(r.begin(), 2, r.front());
  r.insert(r.end(), 2, r.back());
  // Jerk by the third difference (centred on k + 1.5), its square integrated.
  double integral = 0;
  for (std::size_t k = 0; k + 3 < r.size(); ++k) {
    const double jerk = (r[k + 3] - 3 * r[k + 2] + 3 * r[k + 1] - r[k]) / (h * h * h);
    integral += jerk * jerk * h;
  }
  const double T = m.duration_s;
  m.normalized_jerk = std::sqrt(std::pow(T, 5) / (2 * m.path_length_m * m.path_length_m) * integral);
  return m;
}

}  // namespace telenano::training
