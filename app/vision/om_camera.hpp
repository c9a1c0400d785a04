// The optical microscope's camera on the virtual rig: the synthetic OM image
// (app/vision/om_synthetic.hpp) seen through a camera that is rotated, skewed and
// mirrored against the stage axes by a known OmFrame (Eq. 7.14) — the truth
// the frame calibration must recover. The OM panel's frame sources (camera,
// video file, this synthetic view) are in app/vision/frame_source.hpp.
//
// Frames: the camera's OmFrame maps pixels to the lab, the stage-axis frame
// fixed to the AFM head with its origin at the tip (so the tip is seen at
// frame.to_pixel(0)); a sample point q is at lab position q - q_tip, with
// q_tip the sample point under the tip.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "app/vision/om_frame.hpp"
#include "physics/core/image.hpp"
#include "physics/core/scene.hpp"

namespace telenano::vision {

struct OmCamera {
  vision::OmFrame frame;  // pixel -> lab (relative to the tip)
  int width = 640, height = 480;     // Sec. 3.2.1
  double resolution_m = 0.5e-6;      // PSF FWHM (Table 3.1)
  double noise = 1.5 / 255;          // camera noise (of full scale)
  bool cantilever = true;
  double cantilever_angle_deg = 0;   // beam direction in the lab: 0 toward -y, 90 toward +x
  int supersampling = 3;
  std::uint64_t seed = 1;

  Eigen::Vector2d tip_pixel() const { return frame.to_pixel(Eigen::Vector2d::Zero()); }
  // Where a sample point appears with the tip over `tip_on_sample`.
  Eigen::Vector2d pixel_of(const Eigen::Vector2d& sample_m, const Eigen::Vector2d& tip_on_sample_m) const;
  Eigen::Vector2d sample_of(const Eigen::Vector2d& pixel, const Eigen::Vector2d& tip_on_sample_m) const;
};

// A camera like the thesis' (Sec. 3.2.1, Eq. 7.14): 95 nm/pixel, mirrored
// x, the axes rotated by phi and gamma, the tip seen at pixel `tip_px`.
OmCamera thesis_camera(double phi_deg = 2.0, double gamma_deg = 2.6, const Eigen::Vector2d& tip_px = {320, 60});

struct Roi {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// What the camera sees (RGB) with the tip over `tip_on_sample` and these
// particles (sample frame), over the whole frame or a region of it (the
// image then holds only the region; its pixel (0, 0) is the region's
// corner). The substrate is flat Si.
core::Image render_om_frame(const OmCamera& camera, const Eigen::Vector2d& tip_on_sample_m,
                              const std::vector<core::ParticleState>& particles,
                              const std::optional<Roi>& roi = std::nullopt, std::uint64_t seed = 1);

}  // namespace telenano::vision
