// A synthetic top-view optical-microscope image of a sample, for training
// without a camera (Sec. 3.2.1, Table 3.1): 640x480 pixels at 95 nm/pixel,
// reflected-light bright field through an NA 0.5 objective. Computed on the
// CPU with OpenCV at the app edge; the renderer only shows it.
//
// Model: every point reflects the illumination back into the objective only
// where the surface is tilted by less than about asin(NA)/2 = 15° (steeper
// slopes send the specular reflection outside the aperture and look dark);
// Si reflects a neutral grey, gold-coated particles a warm yellow. The image
// is blurred by a Gaussian point-spread function of 0.5 µm FWHM (the
// diffraction-limited resolution of Table 3.1). The cantilever, several µm
// above the focal plane, hides what lies beneath it, the tip included, as a
// dark out-of-focus silhouette (Fig. 3.6). Illumination falls off a little
// towards the corners and the camera adds seeded noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "physics/core/height_map.hpp"
#include "physics/core/image.hpp"
#include "physics/core/scene.hpp"

namespace telenano::vision {

struct OmOptions {
  int width = 640, height = 480;   // Sec. 3.2.1 frame
  double m_per_px = 95e-9;         // Table 3.1 image resolution
  double resolution_m = 0.5e-6;    // PSF full width at half maximum (Table 3.1)
  double numerical_aperture = 0.5; // Table 3.1
  // Field centre; default the map's centre.
  std::optional<Eigen::Vector2d> center_m;
  // Where the tip is (under the cantilever); default the middle of the map's
  // top edge, so that the beam covers what lies beyond the map.
  std::optional<Eigen::Vector2d> tip_m;
  bool cantilever = true;
  // Beam direction from the tip: 0 towards the image top, 90 to the right.
  // Default: away from the field centre through the tip (towards the top
  // when the tip is at the centre), so that the beam hides little of the map.
  std::optional<double> cantilever_angle_deg;
  double cantilever_width_m = 40e-6;
  double cantilever_setback_m = 5e-6;   // free end's point beyond the tip (assets/meshes)
  double cantilever_point_deg = 35;     // half angle of the pointed free end
  double noise = 1.5 / 255;             // camera noise, standard deviation (of full scale)
  std::uint64_t seed = 1;
  int supersampling = 3;                // computed at 3x finer pitch, then averaged
};

// Where a point of the sample lies in the frame synthesize_om_image makes
// with these options: pixels from the frame's top-left corner (x right, +y
// down the rows), at the frame's pitch. For marks drawn over the frame.
Eigen::Vector2d om_pixel_of(const core::HeightMap& surface, const OmOptions& options, const Eigen::Vector2d& sample_m);

// RGB, 8 bit, rows top-down. `surface` gives the relief (its slopes); the
// particles are drawn as gold-coated spheres. Outside the map: flat Si.
core::Image synthesize_om_image(const core::HeightMap& surface,
                                  const std::vector<core::ParticleState>& particles, const OmOptions& options = {});

}  // namespace telenano::vision
