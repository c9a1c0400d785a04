// The operations a level-and-look viewer needs on a HeightMap: statistics,
// levelling, normalization (ẑ of Eq. 4.1), crop, resample and line profiles.
#pragma once

#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::core {

struct HeightStats {
  double min = 0, max = 0, mean = 0;
  double rms = 0;  // RMS roughness: sqrt(mean((z - mean)^2)) (Gwyddion's "RMS (Sq)")
  std::size_t non_finite = 0;  // NaN/Inf samples, excluded from the rest
};
HeightStats stats(const HeightMap& map);

// Coefficients of z ≈ a + bx·x + by·y in sample-centre physical coordinates.
struct Plane {
  double a = 0, bx = 0, by = 0;
};
// Least-squares plane through all finite samples.
Plane fit_plane(const HeightMap& map);
// Subtract the least-squares plane (in place); returns the plane removed.
Plane level_plane(HeightMap& map);
// Subtract each row's median (scan-line offsets), in place.
void level_rows_median(HeightMap& map);

// ẑ = (z - z_min)/(z_max - z_min) ∈ [0,1] (Eq. 4.1). A flat map gives all 0.
HeightMap normalized(const HeightMap& map);

// Sub-rectangle [col0, col0+width) x [row0, row0+height); offsets follow.
HeightMap crop(const HeightMap& map, int col0, int row0, int width, int height);
// Bilinear resample to new_xres x new_yres over the same physical area.
HeightMap resample_bilinear(const HeightMap& map, int new_xres, int new_yres);

// Bilinear value at physical (x, y); clamps to the map's sample centres.
// NaN for a non-finite x or y, or an empty map.
double sample_bilinear(const HeightMap& map, double x_m, double y_m);

struct ProfilePoint {
  double s_m;  // distance along the line from its start
  double x_m, y_m;
  double z;
};
// `samples` equally spaced points from (x0,y0) to (x1,y1), both included
// (samples >= 2), bilinearly interpolated.
std::vector<ProfilePoint> line_profile(const HeightMap& map, double x0_m, double y0_m, double x1_m, double y1_m,
                                       int samples);

}  // namespace telenano::core
