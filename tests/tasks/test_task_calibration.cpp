// Calibrations of the task-based interface (thesis Sec. 7.5.2): the OM frame
// (Eq. 7.14), the surface tilt from two lines and the tip position (Eq. 7.15).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/tasks/surface_tilt.hpp"
#include "app/tasks/tip_calibration.hpp"
#include "app/vision/om_frame.hpp"
#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/imaging/afm_imaging.hpp"
#include "physics/imaging/virtual_sample.hpp"

using namespace telenano;

namespace tp = telenano::physics;
using Eigen::Vector2d;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A camera of known frame sees a particle at q (world, at stage 0) from
// stage positions X: pixel = frame^-1(q + X), plus Gaussian pixel noise.
std::vector<vision::FrameObservation> scan(const vision::OmFrame& truth, double noise_px, std::uint64_t seed) {
  core::SeededRandom rng(seed);
  const Vector2d particle(3e-6, -2e-6);
  std::vector<vision::FrameObservation> obs;
  for (const Vector2d& x : vision::calibration_scan_positions(Vector2d(50e-6, 50e-6), 1e-6, 5)) {
    vision::FrameObservation o;
    o.stage_m = x;
    o.pixel = truth.to_pixel(particle + x) + noise_px * Vector2d(rng.gaussian(), rng.gaussian());
    obs.push_back(o);
  }
  return obs;
}

}  // namespace

TEST(OmFrame, Eq714MatrixIsThePrintedOne) {
  vision::OmFrame f;
  f.scale_m_per_px = 91e-9;
  f.phi_rad = 2 * kDeg;
  f.gamma_rad = 3 * kDeg;
  f.mirrored = true;
  const Eigen::Matrix3d a = f.eq_7_14_matrix(640);
  const double s = f.scale_m_per_px;
  EXPECT_NEAR(a(0, 0), -s * std::cos(f.phi_rad), 1e-20);
  EXPECT_NEAR(a(0, 1), s * std::sin(f.gamma_rad), 1e-20);
  EXPECT_NEAR(a(0, 2), 640 * s * std::cos(f.phi_rad), 1e-18);
  EXPECT_NEAR(a(1, 0), s * std::sin(f.phi_rad), 1e-20);
  EXPECT_NEAR(a(1, 1), s * std::cos(f.gamma_rad), 1e-20);
  EXPECT_NEAR(a(1, 2), -640 * s * std::sin(f.phi_rad), 1e-18);
  // Round trip pixel -> world -> pixel.
  f.offset_m = Vector2d(1e-6, 2e-6);
  const Vector2d p(123.4, 56.7);
  EXPECT_LT((f.to_pixel(f.to_world(p)) - p).norm(), 1e-9);
}

TEST(OmFrame, CalibrationRecoversRotationSkewAndScaleExactly) {
  for (bool mirrored : {true, false}) {
    vision::OmFrame truth;
    truth.scale_m_per_px = 95e-9;
    truth.phi_rad = 4 * kDeg;
    truth.gamma_rad = 2.5 * kDeg;
    truth.mirrored = mirrored;
    const auto obs = scan(truth, 0.0, 1);
    const vision::FrameCalibration c = vision::calibrate_om_frame(obs);
    EXPECT_EQ(c.frame.mirrored, mirrored);
    // Noise-free data: the fit is exact to rounding.
    EXPECT_NEAR(c.frame.scale_m_per_px, truth.scale_m_per_px, 1e-15);
    EXPECT_NEAR(c.frame.phi_rad, truth.phi_rad, 1e-9);
    EXPECT_NEAR(c.frame.gamma_rad, truth.gamma_rad, 1e-9);
    EXPECT_LT(c.rms_residual_m, 1e-15);
    EXPECT_EQ(c.residuals_m.size(), 25u);
  }
}

TEST(OmFrame, CalibrationWithPixelNoiseHasResidualsAtTheNoiseLevel) {
  vision::OmFrame truth;
  truth.scale_m_per_px = 91e-9;
  truth.phi_rad = -3 * kDeg;
  truth.gamma_rad = -3.5 * kDeg;
  const double noise_px = 0.1;
  const vision::FrameCalibration c = vision::calibrate_om_frame(scan(truth, noise_px, 7));
  // 25 points, 5 parameters: the RMS residual is sigma sqrt(2 (25-5)/50)
  // per point in 2-D (~0.13 px for 0.1 px per axis); allow 2x for chance.
  EXPECT_GT(c.rms_residual_px, 0.3 * noise_px);
  EXPECT_LT(c.rms_residual_px, 2.0 * std::sqrt(2.0) * noise_px);
  // The estimates lie within 4 standard errors, and the standard errors
  // are what 0.1 px over a 4 um scan allows (~0.1 px / 44 px ~ 2 mrad).
  EXPECT_LT(std::abs(c.frame.phi_rad - truth.phi_rad), 4 * c.phi_stderr_rad);
  EXPECT_LT(std::abs(c.frame.gamma_rad - truth.gamma_rad), 4 * c.gamma_stderr_rad);
  EXPECT_LT(std::abs(c.frame.scale_m_per_px - truth.scale_m_per_px), 4 * c.scale_stderr_m_per_px);
  EXPECT_LT(c.phi_stderr_rad, 5e-3);
  EXPECT_LT(c.scale_stderr_m_per_px / truth.scale_m_per_px, 5e-3);
}

TEST(OmFrame, CalibrationRefusesTooFewOrCollinearPoints) {
  std::vector<vision::FrameObservation> two(2);
  EXPECT_THROW(vision::calibrate_om_frame(two), telenano::InputError);
  std::vector<vision::FrameObservation> line;
  for (int i = 0; i < 5; ++i) line.push_back({Vector2d(i * 1e-6, 0), Vector2d(10.0 * i, 0)});
  EXPECT_THROW(vision::calibrate_om_frame(line), telenano::InputError);
}

TEST(SurfaceTilt, TwoLinesRecoverTheTiltAndRejectAParticle) {
  const double phi_x = 0.4 * kDeg, phi_y = -0.25 * kDeg;
  core::SeededRandom rng(3);
  std::vector<double> x, zx, y, zy;
  for (int i = 0; i < 101; ++i) {
    const double s = i * 0.2e-6;
    x.push_back(s), zx.push_back(5e-9 + std::tan(phi_x) * s + 0.5e-9 * rng.gaussian());
    y.push_back(s), zy.push_back(-2e-9 + std::tan(phi_y) * s + 0.5e-9 * rng.gaussian());
  }
  // A particle on the x line: 1 um high over 10 points.
  for (int i = 40; i < 50; ++i) zx[std::size_t(i)] += 1e-6;
  const tasks::SurfaceTilt t = tasks::calibrate_surface_tilt(x, zx, y, zy);
  EXPECT_EQ(t.x_line.rejected, 10u);
  EXPECT_EQ(t.y_line.rejected, 0u);
  // 0.5 nm noise over 20 um: slope error ~ 0.5e-9 sqrt(12/101)/20e-6 ~ 1e-5 rad.
  EXPECT_NEAR(t.phi_x_rad, phi_x, 5e-5);
  EXPECT_NEAR(t.phi_y_rad, phi_y, 5e-5);
  EXPECT_NEAR(t.x_line.rms_residual_m, 0.5e-9, 0.15e-9);
  EXPECT_NEAR(t.height_change_m(10e-6, 0), std::tan(phi_x) * 10e-6, 1e-9);
}

TEST(SurfaceTilt, RecoversTheVirtualSampleTiltFromContactImageLines) {
  tp::SampleSpec spec = tp::default_spec(tp::SampleKind::flat);
  spec.tilt_x_deg = 0.5;
  spec.tilt_y_deg = -0.3;
  spec.xres = spec.yres = 128;
  const tp::VirtualSample s = tp::make_sample(spec);
  tp::ScanOptions o;
  o.mode = tp::ScanMode::contact;
  o.noise_m = 0.3e-9;
  const core::HeightMap img = tp::simulate_scan(s, o);
  std::vector<double> x, zx, y, zy;
  for (int c = 0; c < img.xres; ++c) x.push_back(img.x_of_col(c)), zx.push_back(img.at(c, 64));
  for (int r = 0; r < img.yres; ++r) y.push_back(img.y_of_row(r)), zy.push_back(img.at(64, r));
  const tasks::SurfaceTilt t = tasks::calibrate_surface_tilt(x, zx, y, zy);
  EXPECT_NEAR(t.phi_x_rad / kDeg, 0.5, 0.005);
  EXPECT_NEAR(t.phi_y_rad / kDeg, -0.3, 0.005);
}

TEST(TipCalibration, HeightThresholdCentroidFindsTheParticleInATappingImage) {
  tp::SampleSpec spec = tp::default_spec(tp::SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 15e-6;  // Sec. 7.5.2: ~15 x 15 um
  spec.xres = spec.yres = 256;
  spec.placements = {{6.37e-6, 8.91e-6, 0.5e-6}, {12.5e-6, 2.5e-6, 0.242e-6}};
  spec.tilt_x_deg = 0.3;
  const tp::VirtualSample s = tp::make_sample(spec);
  tp::ScanOptions o;
  o.mode = tp::ScanMode::tapping;
  o.noise_m = 1e-9;
  const core::HeightMap img = tp::simulate_scan(s, o);
  const tasks::HeightCentroid c = tasks::height_threshold_centroid(img);
  ASSERT_TRUE(c.found);
  // The bigger particle's connected region, averaged: the tip dilation is
  // symmetric, so the centroid error is pixelisation (~dx/sqrt(pixels)) and
  // the tilt's asymmetry of the threshold contour; 59 nm pixels.
  EXPECT_LT((c.center_m - Vector2d(6.37e-6, 8.91e-6)).norm(), 10e-9);
  EXPECT_NEAR(c.peak_m, 1e-6, 0.05e-6);
}

TEST(TipCalibration, GeneralFormReducesToEq715AndRecoversTheTip) {
  // Unrotated, unmirrored camera: the general form is Eq. 7.15 as printed.
  vision::OmFrame plain;
  plain.scale_m_per_px = 91e-9;
  plain.mirrored = false;
  const Vector2d O(400.0, 250.0), d(3.2e-6, 4.1e-6);
  EXPECT_LT((tasks::tip_pixel(plain, O, d) - tasks::eq_7_15_tip_pixel(O, d, 91e-9)).norm(), 1e-9);
  // Rotated and mirrored: the tip at M; a particle d away on the sample is
  // seen at O = M + L^-1 d; the general form gives M back, the printed one
  // does not.
  vision::OmFrame f;
  f.scale_m_per_px = 95e-9;
  f.phi_rad = 5 * kDeg;
  f.gamma_rad = 5 * kDeg;
  f.mirrored = true;
  const Vector2d M(320.0, 180.0);
  const Vector2d seen = M + f.pixel_delta(d);
  EXPECT_LT((tasks::tip_pixel(f, seen, d) - M).norm(), 1e-9);
  EXPECT_GT((tasks::eq_7_15_tip_pixel(seen, d, f.scale_m_per_px) - M).norm(), 10.0);
}
