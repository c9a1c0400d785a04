#include "render/pick.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace telenano::render {

PickSurface::PickSurface(const core::HeightMap& map) : xres_(map.xres), yres_(map.yres) {
  // The same ẑ the renderer uploads (Eq. 4.1), so that the pick meets what is drawn.
  zhat_ = normalized_heights(map, height_range(map));
  if (zhat_.empty()) return;
  const auto [lo, hi] = std::minmax_element(zhat_.begin(), zhat_.end());
  zhat_min_ = *lo, zhat_max_ = *hi;
}

double PickSurface::zhat(double col, double row) const {
  if (empty()) return 0.0;
  col = std::clamp(col, 0.0, double(xres_ - 1));
  row = std::clamp(row, 0.0, double(yres_ - 1));
  const int c = std::min(int(col), xres_ - 2), r = std::min(int(row), yres_ - 2);
  const double u = col - c, v = row - r;
  const auto at = [&](int cc, int rr) { return double(zhat_[std::size_t(rr) * std::size_t(xres_) + std::size_t(cc)]); };
  return (1 - v) * ((1 - u) * at(c, r) + u * at(c + 1, r)) + v * ((1 - u) * at(c, r + 1) + u * at(c + 1, r + 1));
}

Eigen::Vector3d surface_point(const PickSurface& s, const SceneScale& sc, double col, double row) {
  const double step_x = s.xres() > 1 ? 2 * sc.half_width / (s.xres() - 1) : 0.0;
  const double step_y = s.yres() > 1 ? 2 * sc.half_depth / (s.yres() - 1) : 0.0;
  return {-sc.half_width + col * step_x, sc.half_depth - row * step_y, sc.surface_offset + sc.surface_scale * s.zhat(col, row)};
}

namespace {

// Narrow [t0, t1] to where o + t·d lies in [lo, hi] along one axis; false when empty.
bool clip_slab(double o, double d, double lo, double hi, double& t0, double& t1) {
  if (std::abs(d) < 1e-300) return o >= lo && o <= hi;
  double a = (lo - o) / d, b = (hi - o) / d;
  if (a > b) std::swap(a, b);
  t0 = std::max(t0, a), t1 = std::min(t1, b);
  return t0 <= t1;
}

}  // namespace

std::optional<SurfacePick> pick_3d(const PickSurface& surface, const SceneScale& sc, const CameraFrame& frame, int w,
                                   int h, const Eigen::Vector2d& pixel) {
  if (surface.empty() || w <= 0 || h <= 0 || sc.half_width <= 0 || sc.half_depth <= 0) return std::nullopt;
  // The ray: the pixel's points on the near and far planes (inverse of
  // project_to_pixel), for perspective and orthographic frames alike.
  const Eigen::Matrix4d inverse = (frame.projection.cast<double>() * frame.view.cast<double>()).inverse();
  const double nx = 2.0 * pixel.x() / w - 1.0, ny = 1.0 - 2.0 * pixel.y() / h;
  const auto unproject = [&](double nz) {
    const Eigen::Vector4d p = inverse * Eigen::Vector4d(nx, ny, nz, 1.0);
    return Eigen::Vector3d(p.head<3>() / p.w());
  };
  const Eigen::Vector3d origin = unproject(-1.0), dir = unproject(1.0) - origin;

  // Where the ray is inside the block: the map's rectangle, from the walls'
  // base (the renderer's, below the lowest sample) to the highest sample.
  const double z_top = sc.surface_offset + sc.surface_scale * surface.zhat_max();
  const double z_low = sc.surface_offset + sc.surface_scale * surface.zhat_min();
  const double z_base = std::min(z_low, reference_units(kWallsBase, sc.xy_range));
  const double pad = 1e-9 * (1.0 + std::abs(z_top));
  // A thousandth of a sample around the edges: a point on the edge, projected
  // in float, still picks back onto the map.
  const double edge = 1e-3 * 2 * std::max(sc.half_width / (surface.xres() - 1), sc.half_depth / (surface.yres() - 1));
  double t0 = 0.0, t1 = 1.0;
  if (!clip_slab(origin.x(), dir.x(), -sc.half_width - edge, sc.half_width + edge, t0, t1) ||
      !clip_slab(origin.y(), dir.y(), -sc.half_depth - edge, sc.half_depth + edge, t0, t1) ||
      !clip_slab(origin.z(), dir.z(), z_base - pad, z_top + pad, t0, t1))
    return std::nullopt;

  // Height of the ray above the surface at parameter t.
  const double col_per_x = (surface.xres() - 1) / (2 * sc.half_width);
  const double row_per_y = (surface.yres() - 1) / (2 * sc.half_depth);
  const auto sample_at = [&](double t) {
    const Eigen::Vector3d p = origin + t * dir;
    return Eigen::Vector2d((p.x() + sc.half_width) * col_per_x, (sc.half_depth - p.y()) * row_per_y);
  };
  const auto above = [&](double t) {
    const Eigen::Vector2d s = sample_at(t);
    return origin.z() + t * dir.z() - (sc.surface_offset + sc.surface_scale * surface.zhat(s.x(), s.y()));
  };
  const auto result = [&](double t, bool wall) {
    SurfacePick hit;
    hit.sample = sample_at(t);
    hit.sample.x() = std::clamp(hit.sample.x(), 0.0, double(surface.xres() - 1));
    hit.sample.y() = std::clamp(hit.sample.y(), 0.0, double(surface.yres() - 1));
    hit.graphics = surface_point(surface, sc, hit.sample.x(), hit.sample.y());
    hit.position_m = sc.to_sample(hit.graphics);
    hit.on_wall = wall;
    return hit;
  };
  // Entering below the surface: through a wall of the block.
  if (above(t0) <= 0) return result(t0, true);

  // March in steps of at most a quarter sample across, and 1/64 of the
  // block's height up or down, to the first step below the surface.
  const double samples_across =
      std::hypot(dir.x() * col_per_x, dir.y() * row_per_y) * (t1 - t0);
  const double heights = std::abs(dir.z()) * (t1 - t0) / std::max(z_top - z_base, 1e-12);
  const int steps = int(std::clamp(std::ceil(std::max(4.0 * samples_across, 64.0 * heights)), 1.0, 1e6));
  double prev = t0;
  for (int i = 1; i <= steps; ++i) {
    const double t = t0 + (t1 - t0) * i / steps;
    if (above(t) > 0) {
      prev = t;
      continue;
    }
    // Bisection between the last point above and the first below.
    double a = prev, b = t;
    for (int k = 0; k < 60 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++k) {
      const double m = 0.5 * (a + b);
      (above(m) > 0 ? a : b) = m;
    }
    return result(0.5 * (a + b), false);
  }
  return std::nullopt;
}

}  // namespace telenano::render
