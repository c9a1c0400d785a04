#include "render/scene_scale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace telenano::render {

HeightRange height_range(const core::HeightMap& map) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double z : map.data)
    if (std::isfinite(z)) {
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  HeightRange r;
  if (!(lo <= hi)) return r;  // no finite sample
  r.min = lo;
  r.max = hi;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  r.flat = !(hi - lo > 1e-18 && hi - lo > 1e-12 * magnitude);
  return r;
}

SceneScale make_scene_scale(const core::HeightMap& map, const HeightRange& range, double xy_range,
                            double z_range, std::optional<std::pair<double, double>> objects) {
  SceneScale s;
  s.xy_range = xy_range;
  s.z_range = z_range;
  // Eq. 4.2: the longer physical side spans xy_range.
  const double longest_m = std::max(map.xres * map.dx_m(), map.yres * map.dy_m());
  s.alpha_xy = longest_m > 0 ? xy_range / longest_m : 1.0;
  s.x_center_m = map.xoff_m + 0.5 * map.xreal_m;
  s.y_center_m = map.yoff_m + 0.5 * map.yreal_m;
  double lo = range.min, hi = range.max;
  if (objects) {
    lo = std::min(lo, objects->first);
    hi = std::max(hi, objects->second);
  }
  s.z_min = lo;
  s.z_max = hi;
  s.flat = !(hi - lo > 1e-18 && hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi)));
  // Eq. 4.3; with no Δz at all, objects are drawn unexaggerated.
  s.alpha_z = s.flat ? s.alpha_xy : z_range / (hi - lo);
  s.surface_scale = range.flat ? 0.0 : s.alpha_z * (range.max - range.min);
  s.surface_offset = s.alpha_z * (range.min - lo);
  s.half_width = 0.5 * s.alpha_xy * std::max(map.xres - 1, 0) * map.dx_m();
  s.half_depth = 0.5 * s.alpha_xy * std::max(map.yres - 1, 0) * map.dy_m();
  return s;
}

std::vector<float> normalized_heights(const core::HeightMap& map, const HeightRange& range) {
  std::vector<float> out(map.data.size(), 0.0f);
  if (range.flat) return out;
  const double inv = 1.0 / (range.max - range.min);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double z = map.data[i];
    out[i] = std::isfinite(z) ? float(std::clamp((z - range.min) * inv, 0.0, 1.0)) : 0.0f;
  }
  return out;
}

}  // namespace telenano::render
