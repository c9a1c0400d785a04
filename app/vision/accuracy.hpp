// How far each particle detector (app/vision/detect.hpp) lands from the true
// centre on the synthetic OM view (app/vision/om_camera.hpp): particles at
// random sub-pixel positions, clicked at random points on them, under three
// imaging conditions. Used by `telenano bench detect` and the tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/vision/detect.hpp"

namespace telenano::vision {

struct ImagingCondition {
  const char* name;
  double noise;          // camera noise, of full scale
  double resolution_m;   // PSF FWHM
};
// clean (no noise, 0.5 um PSF of Table 3.1), camera (1.5/255 noise, the
// synthetic view's default), noisy-blurred (6/255 noise, 0.9 um PSF).
const std::vector<ImagingCondition>& imaging_conditions();

struct DetectorAccuracy {
  std::string method, condition;
  double radius_m = 0;
  int trials = 0, found = 0;
  double mean_error_px = 0, rms_error_px = 0, max_error_px = 0;
  double ms_per_detection = 0;
};

// `trials` particles per method, condition and radius (1 um and 0.5 um);
// clicks uniform within `click_spread` x radius of the centre.
std::vector<DetectorAccuracy> measure_detector_accuracy(int trials, std::uint64_t seed = 1, double click_spread = 0.5);

}  // namespace telenano::vision
