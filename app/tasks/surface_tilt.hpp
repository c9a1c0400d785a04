// Surface alignment calibration (thesis Sec. 7.5.2, Figs. 7.9-7.10): the
// sample surface and the stage's xy motion are not parallel; two contact-
// mode lines, one along x and one along y where there is no particle, give
// the orientation angles phi_x and phi_y.
//
// Convention (the one physics/imaging/virtual_sample.hpp uses for SampleSpec tilt):
// the surface height rises by tan(phi_x) per metre of x and tan(phi_y) per
// metre of y, x and y being the tip's position over the sample. The fit is a
// straight line per scan line; points farther than `reject_sigma` robust
// standard deviations from it (a particle, a dust grain, a spike) are
// dropped and the line refitted, until none is.
#pragma once

#include <cstddef>
#include <span>

namespace telenano::tasks {

struct LineFit {
  double slope = 0;          // dz/ds
  double intercept_m = 0;    // z at s = 0
  double rms_residual_m = 0; // of the points kept
  double max_residual_m = 0;
  std::size_t used = 0, rejected = 0;
};
// InputError for fewer than 3 points, unequal lengths or no spread in s.
LineFit fit_scan_line(std::span<const double> s_m, std::span<const double> z_m, double reject_sigma = 4.0);

struct SurfaceTilt {
  double phi_x_rad = 0, phi_y_rad = 0;
  LineFit x_line, y_line;
  // Height change of the surface for a tip move by (dx, dy) over the sample.
  double height_change_m(double dx_m, double dy_m) const;
};
// From a line along x (positions x, heights z) and one along y.
SurfaceTilt calibrate_surface_tilt(std::span<const double> x_m, std::span<const double> zx_m,
                                   std::span<const double> y_m, std::span<const double> zy_m,
                                   double reject_sigma = 4.0);

}  // namespace telenano::tasks
