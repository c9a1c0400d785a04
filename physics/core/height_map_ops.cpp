#include "physics/core/height_map_ops.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/core/error.hpp"

namespace telenano::core {

HeightStats stats(const HeightMap& map) {
  HeightStats s;
  double sum = 0;
  std::size_t n = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  for (double z : map.data) {
    if (!std::isfinite(z)) {
      ++s.non_finite;
      continue;
    }
    s.min = std::min(s.min, z);
    s.max = std::max(s.max, z);
    sum += z;
    ++n;
  }
  if (n == 0) return HeightStats{0, 0, 0, 0, s.non_finite};
  s.mean = sum / double(n);
  double ss = 0;
  for (double z : map.data)
    if (std::isfinite(z)) ss += (z - s.mean) * (z - s.mean);
  s.rms = std::sqrt(ss / double(n));
  return s;
}

// Normal equations of the 3-parameter fit, accumulated in coordinates centred
// on the map so that the system stays well conditioned for nm-sized steps.
Plane fit_plane(const HeightMap& map) {
  const double xc = map.xoff_m + 0.5 * map.xreal_m, yc = map.yoff_m + 0.5 * map.yreal_m;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int r = 0; r < map.yres; ++r) {
    const double y = map.y_of_row(r) - yc;
    for (int c = 0; c < map.xres; ++c) {
      const double z = map.at(c, r);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d v(1.0, map.x_of_col(c) - xc, y);
      A += v * v.transpose();
      b += v * z;
    }
  }
  Eigen::Vector3d p = A.ldlt().solve(b);
  if (!p.allFinite()) p = Eigen::Vector3d(b(0) / std::max(A(0, 0), 1.0), 0, 0);
  Plane plane;
  plane.bx = p(1);
  plane.by = p(2);
  plane.a = p(0) - p(1) * xc - p(2) * yc;
  return plane;
}

Plane level_plane(HeightMap& map) {
  const Plane p = fit_plane(map);
  for (int r = 0; r < map.yres; ++r) {
    const double y = map.y_of_row(r);
    for (int c = 0; c < map.xres; ++c) map.at(c, r) -= p.a + p.bx * map.x_of_col(c) + p.by * y;
  }
  return p;
}

void level_rows_median(HeightMap& map) {
  std::vector<double> row;
  row.reserve(std::size_t(map.xres));
  for (int r = 0; r < map.yres; ++r) {
    row.clear();
    for (int c = 0; c < map.xres; ++c)
      if (std::isfinite(map.at(c, r))) row.push_back(map.at(c, r));
    if (row.empty()) continue;
    const std::size_t mid = row.size() / 2;
    std::nth_element(row.begin(), row.begin() + std::ptrdiff_t(mid), row.end());
    double med = row[mid];
    if (row.size() % 2 == 0) {
      const double lower = *std::max_element(row.begin(), row.begin() + std::ptrdiff_t(mid));
      med = 0.5 * (med + lower);
    }
    for (int c = 0; c < map.xres; ++c) map.at(c, r) -= med;
  }
}

HeightMap normalized(const HeightMap& map) {
  HeightMap out = map;
  const HeightStats s = stats(map);
  const double range = s.max - s.min;
  for (double& z : out.data) z = (range > 0 && std::isfinite(z)) ? (z - s.min) / range : 0.0;
  out.z_unit = "";
  return out;
}

HeightMap crop(const HeightMap& map, int col0, int row0, int width, int height) {
  if (col0 < 0 || row0 < 0 || width <= 0 || height <= 0 || col0 + width > map.xres || row0 + height > map.yres)
    throw InputError("crop: rectangle " + std::to_string(col0) + "," + std::to_string(row0) + " " +
                     std::to_string(width) + "x" + std::to_string(height) + " is outside the " +
                     std::to_string(map.xres) + "x" + std::to_string(map.yres) + " map");
  HeightMap out = map;
  out.xres = width;
  out.yres = height;
  out.xreal_m = map.dx_m() * width;
  out.yreal_m = map.dy_m() * height;
  out.xoff_m = map.xoff_m + map.dx_m() * col0;
  out.yoff_m = map.yoff_m + map.dy_m() * row0;
  out.data.resize(std::size_t(width) * std::size_t(height));
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) out.at(c, r) = map.at(col0 + c, row0 + r);
  return out;
}

double sample_bilinear(const HeightMap& map, double x_m, double y_m) {
  // No sample is nearest to a non-finite point (its index would be NaN).
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || map.empty()) return std::numeric_limits<double>::quiet_NaN();
  // Continuous sample index, clamped to the sample centres.
  const double fc = std::clamp((x_m - map.xoff_m) / map.dx_m() - 0.5, 0.0, double(map.xres - 1));
  const double fr = std::clamp((y_m - map.yoff_m) / map.dy_m() - 0.5, 0.0, double(map.yres - 1));
  const int c0 = std::min(int(fc), map.xres - 1), r0 = std::min(int(fr), map.yres - 1);
  const int c1 = std::min(c0 + 1, map.xres - 1), r1 = std::min(r0 + 1, map.yres - 1);
  const double tx = fc - c0, ty = fr - r0;
  const double top = map.at(c0, r0) * (1 - tx) + map.at(c1, r0) * tx;
  const double bottom = map.at(c0, r1) * (1 - tx) + map.at(c1, r1) * tx;
  return top * (1 - ty) + bottom * ty;
}

HeightMap resample_bilinear(const HeightMap& map, int new_xres, int new_yres) {
  HeightMap out(new_xres, new_yres, map.xreal_m, map.yreal_m);
  out.xoff_m = map.xoff_m;
  out.yoff_m = map.yoff_m;
  out.xy_unit = map.xy_unit;
  out.z_unit = map.z_unit;
  out.title = map.title;
  out.metadata = map.metadata;
  for (int r = 0; r < new_yres; ++r)
    for (int c = 0; c < new_xres; ++c) out.at(c, r) = sample_bilinear(map, out.x_of_col(c), out.y_of_row(r));
  return out;
}

std::vector<ProfilePoint> line_profile(const HeightMap& map, double x0, double y0, double x1, double y1,
                                       int samples) {
  if (samples < 2) throw InputError("line profile: need at least 2 samples");
  std::vector<ProfilePoint> pts(static_cast<std::size_t>(samples));
  const double length = std::hypot(x1 - x0, y1 - y0);
  for (int i = 0; i < samples; ++i) {
    const double t = double(i) / double(samples - 1);
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    pts[std::size_t(i)] = {t * length, x, y, sample_bilinear(map, x, y)};
  }
  return pts;
}

}  // namespace telenano::core
