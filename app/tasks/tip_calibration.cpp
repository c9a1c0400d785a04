#include "app/tasks/tip_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::tasks {

namespace {

// Least-squares plane z = a + bx c + by r (pixel indices) over the pixels
// with use[i]; false when they do not span a plane.
bool fit_plane_pixels(const core::HeightMap& m, const std::vector<char>& use, Eigen::Vector3d& coef) {
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int r = 0; r < m.yres; ++r)
    for (int c = 0; c < m.xres; ++c) {
      const std::size_t i = std::size_t(r) * std::size_t(m.xres) + std::size_t(c);
      if (!use[i] || !std::isfinite(m.data[i])) continue;
      const Eigen::Vector3d v(1.0, double(c), double(r));
      n += v * v.transpose();
      rhs += v * m.data[i];
    }
  if (std::abs(n.determinant()) < 1e-9 * std::max(1.0, n.squaredNorm())) return false;
  coef = n.ldlt().solve(rhs);
  return true;
}

std::vector<double> levelled(const core::HeightMap& m, const Eigen::Vector3d& coef) {
  std::vector<double> z(m.data.size());
  for (int r = 0; r < m.yres; ++r)
    for (int c = 0; c < m.xres; ++c) {
      const std::size_t i = std::size_t(r) * std::size_t(m.xres) + std::size_t(c);
      z[i] = m.data[i] - (coef(0) + coef(1) * c + coef(2) * r);
    }
  return z;
}

}  // namespace

HeightCentroid height_threshold_centroid(const core::HeightMap& map, double threshold_fraction,
                                         const std::optional<Eigen::Vector2d>& near_m) {
  map.validate();
  if (!(threshold_fraction > 0 && threshold_fraction < 1))
    throw InputError("height threshold centroid: the threshold fraction must lie in (0, 1)");
  if (map.xres < 3 || map.yres < 3) throw InputError("height threshold centroid: the image is too small");
  const std::size_t n = map.data.size();
  // Substrate, first guess: the plane through the lower half of the heights.
  std::vector<double> sorted;
  for (double v : map.data)
    if (std::isfinite(v)) sorted.push_back(v);
  if (sorted.size() < 3) return {};
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<char> use(n);
  for (std::size_t i = 0; i < n; ++i) use[i] = std::isfinite(map.data[i]) && map.data[i] <= median;
  Eigen::Vector3d coef;
  if (!fit_plane_pixels(map, use, coef)) return {};
  std::vector<double> z = levelled(map, coef);
  // Then twice: the plane through the pixels well below the threshold.
  double peak = 0;
  for (int pass = 0; pass < 2; ++pass) {
    peak = -1e300;
    for (double v : z)
      if (std::isfinite(v)) peak = std::max(peak, v);
    for (std::size_t i = 0; i < n; ++i) use[i] = std::isfinite(z[i]) && z[i] < 0.5 * threshold_fraction * peak;
    if (!fit_plane_pixels(map, use, coef)) break;
    z = levelled(map, coef);
  }
  HeightCentroid out;
  std::size_t top = 0;
  peak = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(z[i]) && z[i] > peak) peak = z[i], top = i;
  out.peak_m = peak;
  out.threshold_m = threshold_fraction * peak;
  if (!(peak > 0)) return out;
  if (near_m) {
    double best = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::isfinite(z[i]) && z[i] >= out.threshold_m)) continue;
      const int c = int(i % std::size_t(map.xres)), r = int(i / std::size_t(map.xres));
      const double d = (Eigen::Vector2d(map.x_of_col(c), map.y_of_row(r)) - *near_m).squaredNorm();
      if (d < best) best = d, top = i;
    }
  }
  // The connected region above the threshold around that pixel.
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> stack{top};
  seen[top] = 1;
  double sx = 0, sy = 0;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    const int c = int(i % std::size_t(map.xres)), r = int(i / std::size_t(map.xres));
    sx += map.x_of_col(c), sy += map.y_of_row(r);
    ++out.pixels;
    const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int cc = c + dc[k], rr = r + dr[k];
      if (cc < 0 || rr < 0 || cc >= map.xres || rr >= map.yres) continue;
      const std::size_t j = std::size_t(rr) * std::size_t(map.xres) + std::size_t(cc);
      if (!seen[j] && std::isfinite(z[j]) && z[j] >= out.threshold_m) seen[j] = 1, stack.push_back(j);
    }
  }
  out.found = out.pixels > 0;
  out.center_m = Eigen::Vector2d(sx, sy) / double(out.pixels);
  return out;
}

Eigen::Vector2d eq_7_15_tip_pixel(const Eigen::Vector2d& particle_pixel, const Eigen::Vector2d& particle_afm_m,
                                  double scale_m_per_px) {
  if (!(scale_m_per_px > 0)) throw InputError("Eq. 7.15: the scale must be > 0");
  return particle_pixel - particle_afm_m / scale_m_per_px;
}

Eigen::Vector2d tip_pixel(const vision::OmFrame& frame, const Eigen::Vector2d& particle_pixel,
                          const Eigen::Vector2d& particle_from_tip_m) {
  return particle_pixel - frame.pixel_delta(particle_from_tip_m);
}

}  // namespace telenano::tasks
