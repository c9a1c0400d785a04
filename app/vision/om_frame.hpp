// The optical microscope's image-to-world frame (thesis Sec. 3.2.1 and
// 7.5.2, Eq. 7.14) and its least-squares calibration from a particle
// tracked during a controlled xy scan of the stage (Fig. 7.7).
//
// "World" is the AFM positioner's xy motion space (Sec. 3.2.1): a stage move
// by d shifts everything on the sample by d in it. Pixels are continuous
// image coordinates with the origin at the image's top-left corner (pixel
// (c, r) covers [c, c+1) x [r, r+1), its centre is (c + 0.5, r + 0.5)).
//
// Eq. 7.14 writes the map as x_um = A x_p with
//     A = [ -s cos(phi)   s sin(gamma)   640 s cos(phi) ]
//         [  s sin(phi)   s cos(gamma)  -640 s sin(phi) ]
//         [  0            0              1              ]
// i.e. one scale s, a rotation phi of the image x axis and gamma of the y
// axis (gamma != phi is a non-orthogonal camera), world x mirrored against
// image x, and the world origin at pixel (640, 0). Here the linear part is
//     L = s diag(m, 1) [cos(phi)  -sin(gamma)]      m = -1: mirrored (Eq. 7.14)
//                      [sin(phi)   cos(gamma)]      m = +1: not mirrored
// and the offset is free (where the world origin falls depends on where the
// stage was when the scan started), so the fit has five unknowns: s, phi,
// gamma and the offset (2).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace telenano::vision {

struct OmFrame {
  double scale_m_per_px = 95e-9;  // s (Sec. 3.2.1: ~95 nm/pixel; Eq. 7.15: 0.091 um/pixel)
  double phi_rad = 0;             // rotation of the image x axis (Eq. 7.14)
  double gamma_rad = 0;           // rotation of the image y axis (Eq. 7.14)
  bool mirrored = true;           // world x against image x (Eq. 7.14's -s cos phi)
  Eigen::Vector2d offset_m{0, 0}; // world position of pixel (0, 0)

  Eigen::Matrix2d linear() const;
  Eigen::Vector2d to_world(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& world_m) const;
  // World displacement of a pixel displacement, and the inverse.
  Eigen::Vector2d world_delta(const Eigen::Vector2d& pixel_delta) const { return linear() * pixel_delta; }
  Eigen::Vector2d pixel_delta(const Eigen::Vector2d& world_delta_m) const;
  // Eq. 7.14's 3x3 matrix as printed: the same linear part, with the world
  // origin moved to pixel (image_width_px, 0).
  Eigen::Matrix3d eq_7_14_matrix(double image_width_px = 640) const;
};

// One observation of the calibration scan: where the stage was (world, m)
// and where the tracked particle was seen (pixels).
struct FrameObservation {
  Eigen::Vector2d stage_m{0, 0};
  Eigen::Vector2d pixel{0, 0};
};

struct FrameCalibration {
  OmFrame frame;                    // the fitted frame (offset: pixel 0 at the stage origin of the data)
  double rms_residual_m = 0;        // world residual |stage - A pixel - t|
  double max_residual_m = 0;
  double rms_residual_px = 0;       // the same divided by s
  std::vector<double> residuals_m;  // per observation
  // Standard errors of the fitted values (from the residual variance and
  // the Gauss-Newton normal matrix).
  double scale_stderr_m_per_px = 0, phi_stderr_rad = 0, gamma_stderr_rad = 0;
  // The unconstrained affine fit: the scales of its two columns (equal for a
  // camera Eq. 7.14 describes; their ratio shows anisotropy).
  double affine_scale_x_m_per_px = 0, affine_scale_y_m_per_px = 0;
  int iterations = 0;
};

// Least squares over the observations (at least 3, not collinear; InputError
// otherwise). The world origin of the data is arbitrary (the stage positions
// are relative to any fixed point): the particle's own position goes into the
// offset. m (mirrored) is taken from the sign of the affine fit's
// determinant.
FrameCalibration calibrate_om_frame(std::span<const FrameObservation> observations);

// The stage positions of a square calibration scan (Fig. 7.7): n x n points
// `step_m` apart, row by row, centred on `center_m`.
std::vector<Eigen::Vector2d> calibration_scan_positions(const Eigen::Vector2d& center_m, double step_m, int n);

}  // namespace telenano::vision
