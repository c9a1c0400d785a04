// Mouse picking in the 3-D view on the CPU: the ray through a pixel of the
// view, cast against the height surface the renderer draws (the map's ẑ of
// Eq. 4.1 under the scaling of Eq. 4.2-4.3, bilinear between sample
// centres), gives the first point of the surface it meets. The ray marches
// in steps of a quarter sample and the crossing is refined by bisection.
//
//   const render::PickSurface surface(map);          // once per map
//   const auto sc = renderer.scene_scale(settings, scene);
//   const auto frame = renderer.camera(viewport, settings, scene);
//   if (auto hit = render::pick_3d(surface, sc, frame, w, h, {px, py}))
//     use(hit->position_m);   // x, y from the map's top-left corner, y down; z
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "physics/core/height_map.hpp"
#include "render/camera.hpp"
#include "render/scene_scale.hpp"

namespace telenano::render {

// The surface as drawn: ẑ of every sample (non-finite samples at 0, like the
// renderer's upload) and the map's shape.
class PickSurface {
 public:
  PickSurface() = default;
  explicit PickSurface(const core::HeightMap& map);
  bool empty() const { return xres_ < 2 || yres_ < 2; }
  int xres() const { return xres_; }
  int yres() const { return yres_; }
  // Bilinear ẑ at fractional (column, row), clamped to the map.
  double zhat(double col, double row) const;
  double zhat_min() const { return zhat_min_; }
  double zhat_max() const { return zhat_max_; }

 private:
  int xres_ = 0, yres_ = 0;
  std::vector<float> zhat_;
  double zhat_min_ = 0.0, zhat_max_ = 0.0;
};

// Graphics point of the surface at fractional (column, row): sample (0, 0)
// at (-half_width, +half_depth), z = surface_offset + surface_scale·ẑ.
Eigen::Vector3d surface_point(const PickSurface& surface, const SceneScale& scale, double col, double row);

struct SurfacePick {
  Eigen::Vector2d sample;      // (column, row), fractional; integers are sample centres
  Eigen::Vector3d position_m;  // x, y in metres (the map's coordinates: y grows down), z in the map's z unit
  Eigen::Vector3d graphics;    // the point in graphics units
  bool on_wall = false;        // the ray came in through a side of the block (hit at the map's edge)
};

// The first surface point on the ray through `pixel` (x right, y down, from
// the viewport's top-left corner, continuous like project_to_pixel's
// output) of a viewport of w × h pixels. nullopt: the ray misses the map.
std::optional<SurfacePick> pick_3d(const PickSurface& surface, const SceneScale& scale, const CameraFrame& frame,
                                   int viewport_width_px, int viewport_height_px, const Eigen::Vector2d& pixel);

}  // namespace telenano::render
