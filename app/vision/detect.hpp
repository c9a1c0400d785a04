// Particle selection by a click on the optical-microscope image (thesis
// Sec. 7.5.2, "Selection of the Particle"), OpenCV at the app edge.
//
// Pixel coordinates are continuous with the origin at the image's top-left
// corner: pixel (c, r) covers [c, c+1) x [r, r+1) (app/vision/om_frame.hpp).
//
// Methods:
//  threshold   the thesis' algorithm: a window of +-L around the click; every
//              pixel whose three channels pass the threshold T_p is averaged
//              (the printed recursion m = (m + i)/(n + 1) is not a mean; the
//              running mean m = (n m + i)/(n + 1) is what it means). The
//              printed test is "brighter than T_p"; a gold-coated particle
//              under bright-field reflection is dark on bright Si (its
//              slopes send the light outside the aperture), so the polarity
//              is a choice, automatic by default (the click is on the
//              particle: darker or brighter than the window's border).
//  components  robust: contrast |I - background| (background = the median
//              of the window's border), Otsu threshold, the connected
//              component under (or nearest to) the click with its holes
//              filled, then the contrast-weighted centroid over a disc
//              around it, re-centred until it moves less than 1e-3 px.
//  ellipse     the same component, then its edge found to a fraction of a
//              pixel on 64 rays from its centre (where the contrast crosses
//              the Otsu level, linearly interpolated) and an ellipse fitted
//              to those points (cv::fitEllipse): its centre.
// The robust methods' window follows the particle: when the click is
// off-centre it is re-centred on the first estimate and the method runs
// again. The thesis' window stays where the click put it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "physics/core/image.hpp"

namespace telenano::vision {

enum class DetectMethod { threshold, components, ellipse };
const char* detect_method_name(DetectMethod m);
std::optional<DetectMethod> parse_detect_method(std::string_view name);
// "threshold|components|ellipse"
std::string detect_method_list();

enum class Polarity { automatic, bright, dark };

struct DetectOptions {
  DetectMethod method = DetectMethod::components;
  // Half size of the search window, L_x = L_y (the thesis' maximum particle
  // extent); 0: 2.5 times the expected radius, or 24 px.
  int window_px = 0;
  double expected_radius_px = 0;  // 0: unknown
  // threshold: T_p in 0..255; < 0: half way between the background and the
  // particle's extreme in the window.
  int threshold = -1;
  Polarity polarity = Polarity::automatic;
  bool recenter = true;  // robust methods: run again on a window centred on the first estimate
};

struct Detection {
  bool found = false;
  Eigen::Vector2d center_px{0, 0};
  double radius_px = 0;   // equivalent radius of the particle's region (optical, blur included)
  int pixels = 0;         // pixels averaged (threshold) or in the component
  double contrast = 0;    // peak |I - background| / 255
  std::string why;        // when not found
};

// RGB or RGBA 8-bit frame (core::Image). Never throws for a click outside
// the image: found = false with the reason.
Detection detect_particle(const core::Image& frame, const Eigen::Vector2d& click_px,
                          const DetectOptions& options = {});

// Every particle in the frame, as if each had been clicked: the pixels that
// differ from the frame's background (its median) by more than 6 robust
// sigma (MAD), grouped into 8-connected regions; each region of a particle's
// size (with an expected radius: equivalent radius 0.4 to 2.5 times it, so
// the cantilever's silhouette is not one; without: 2 to 60 px) that does
// not touch the frame's edge is handed to detect_particle at its centroid
// (options.method; threshold is taken as components, the thesis' window
// needs a click). Duplicates (centres within a radius) are dropped; sorted
// by row, then column. Found ones only.
std::vector<Detection> detect_all(const core::Image& frame, const DetectOptions& options = {});

}  // namespace telenano::vision
