// Tip position calibration (thesis Sec. 7.5.2, Fig. 7.8, Eq. 7.15). The tip
// sits under the cantilever and the optical microscope cannot see it. A
// particle close to the cantilever's end is located twice: in the OM image
// (pixel O, by the particle detector) and in a tapping-mode AFM image of
// about 15 x 15 um scanned around the tip (by thresholding the heights and
// averaging the thresholded pixels). The AFM image says where the particle
// lies relative to the tip on the sample; the OM frame turns that into
// pixels, which puts the tip at pixel M.
//
// Eq. 7.15 as printed,  x_M = x_O - x_O^um / s,  y_M = y_O - y_O^um / s,
// is the special case of an unrotated, unmirrored camera (A = s I) with the
// AFM image origin where the tip was when the OM frame was taken. With a
// calibrated frame (app/vision/om_frame.hpp) the general form is
//     M = O - L^-1 d,   d = particle position on the sample - tip position on the sample
// (L the frame's linear part), which the code uses; eq_7_15_tip_pixel() is
// the printed form, for comparison.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "app/vision/om_frame.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::tasks {

struct HeightCentroid {
  bool found = false;
  Eigen::Vector2d center_m{0, 0};  // in the map's coordinates (its offsets included)
  std::size_t pixels = 0;          // thresholded pixels averaged
  double threshold_m = 0;          // height threshold used (above the levelled substrate)
  double peak_m = 0;               // highest levelled height
};

// The thesis' particle finder in an AFM image: level the substrate (a plane
// fitted to the pixels below the threshold, twice), threshold the heights at
// `threshold_fraction` of the peak above the substrate, and average the
// positions of the connected thresholded region that contains the highest
// pixel (so that a second particle in the image does not pull the mean) or,
// given `near_m` (map coordinates), the thresholded pixel nearest to it (the
// particle brought there: two particles of one size are equally high, and
// the one cut by the image's edge must not win on a nanometre of noise).
HeightCentroid height_threshold_centroid(const core::HeightMap& afm_image, double threshold_fraction = 0.5,
                                         const std::optional<Eigen::Vector2d>& near_m = std::nullopt);

// Eq. 7.15 as printed (pixels; particle_afm_m from the AFM image origin; s in m/pixel).
Eigen::Vector2d eq_7_15_tip_pixel(const Eigen::Vector2d& particle_pixel, const Eigen::Vector2d& particle_afm_m,
                                  double scale_m_per_px);

// The general form: `particle_from_tip_m` is the particle centre minus the
// tip position on the sample, in world (stage) axes.
Eigen::Vector2d tip_pixel(const vision::OmFrame& frame, const Eigen::Vector2d& particle_pixel,
                          const Eigen::Vector2d& particle_from_tip_m);

}  // namespace telenano::tasks
