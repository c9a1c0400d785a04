// The map from sample coordinates (metres, z in the map's unit) to graphics
// coordinates, Eq. 4.1-4.3:
//   r_ij = (iΔx, jΔy, z_ij), ẑ = (z - z_min)/(z_max - z_min) ∈ [0,1],
//   α_xy = xy_range / max(SizeX·Δx, SizeY·Δy),   α_z = z_range / Δz.
// The map is centred on the origin in x and y; graphics +x is the map's +x
// (columns), graphics +y is the map's -y (rows grow down the image, so row 0
// is the far edge seen from the default camera and the top edge seen from
// above), graphics z = α_z·(z - z_min) = z_range·ẑ.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::render {

// The drawing's reference scale: Eq. 4.2's default xy_range (3.0 graphics
// units for the map's longer side, DESIGN.md). Sizes the views give in
// graphics units (the enlarged tip, the block's base, the labels' offsets)
// are stated at this reference and grow with xy_range, so that they keep
// their share of the drawing.
inline constexpr double kReferenceXyRange = 3.0;
// `size` reference units in graphics units at `xy_range`.
inline double reference_units(double size, double xy_range) { return size * xy_range / kReferenceXyRange; }
// The block's base (the walls' bottom) below graphics z = 0, in reference units.
inline constexpr double kWallsBase = -0.05;
// Eq. 4.3's default z_range: the full height range spans 1.0 graphics unit.
inline constexpr double kDefaultZRange = 1.0;

struct SceneScale {
  double xy_range = kReferenceXyRange;  // graphics size of the map's longer side (Eq. 4.2)
  double z_range = kDefaultZRange;  // graphics height of the full height range (Eq. 4.3)
  double alpha_xy = 0.0;  // graphics units per metre
  double alpha_z = 0.0;   // graphics units per z unit (α_xy when the map is flat)
  double x_center_m = 0.0, y_center_m = 0.0;
  double z_min = 0.0, z_max = 0.0;  // height range of the finite samples
  bool flat = true;                 // Δz is zero or numerical noise
  // The surface in graphics z: surface_offset + surface_scale·ẑ (ẑ of the
  // map, Eq. 4.1). Equal to z_range·ẑ unless scene objects (particles drawn
  // over a substrate scan) widen the height range.
  double surface_scale = 1.0, surface_offset = 0.0;
  // Graphics half extents of the drawn surface (between sample centres).
  double half_width = 0.0, half_depth = 0.0;

  Eigen::Vector3d to_graphics(double x_m, double y_m, double z) const {
    return {alpha_xy * (x_m - x_center_m), -alpha_xy * (y_m - y_center_m), alpha_z * (z - z_min)};
  }
  Eigen::Vector3d to_graphics(const Eigen::Vector3d& p) const { return to_graphics(p.x(), p.y(), p.z()); }
  // Sample coordinates of a graphics point (inverse of to_graphics).
  Eigen::Vector3d to_sample(const Eigen::Vector3d& g) const {
    return {x_center_m + g.x() / alpha_xy, y_center_m - g.y() / alpha_xy, z_min + g.z() / alpha_z};
  }
};

// Height range of a map's finite samples and whether it is flat: Δz below
// 1e-18 (any SI unit: femto-scale and below is no instrument's resolution;
// levelling a plane leaves residues around 1e-22 m) or below 1e-12 of the
// values' magnitude (a constant offset with rounding noise).
struct HeightRange {
  double min = 0.0, max = 0.0;
  bool flat = true;
};
HeightRange height_range(const core::HeightMap& map);

// Eq. 4.2-4.3 for `map` with the given ranges (both > 0). `objects`, when
// given, is the height range of what is drawn over the map (particles):
// Δz of Eq. 4.3 then spans the map and the objects, so that spheres on a
// nearly flat substrate keep a sensible shape.
SceneScale make_scene_scale(const core::HeightMap& map, const HeightRange& range, double xy_range,
                            double z_range, std::optional<std::pair<double, double>> objects = std::nullopt);

// ẑ of Eq. 4.1 as floats (row-major like the map); non-finite samples and a
// flat map give 0.
std::vector<float> normalized_heights(const core::HeightMap& map, const HeightRange& range);

}  // namespace telenano::render
