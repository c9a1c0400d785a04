// Simulated scans: the three modes and the seeded scanner artefacts.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/imaging/afm_imaging.hpp"
#include "physics/imaging/dilation.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

VirtualSample small_particles() {
  SampleSpec spec = default_spec(SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 4e-6;
  spec.xres = spec.yres = 128;
  spec.count = 3, spec.radii_m = {0.5e-6};
  return make_sample(spec);
}

double max_abs_difference(const HeightMap& a, const HeightMap& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  return worst;
}

}  // namespace

TEST(AfmImaging, ModeNamesRoundTrip) {
  for (ScanMode m : {ScanMode::true_surface, ScanMode::contact, ScanMode::tapping})
    EXPECT_EQ(parse_scan_mode(scan_mode_name(m)), m);
  EXPECT_FALSE(parse_scan_mode("lateral"));
}

TEST(AfmImaging, ModesAreTrueDilationAndBluntedDilation) {
  const VirtualSample s = small_particles();
  ScanOptions o;
  o.tip = TipShape::cone(20, 30e-9);
  o.mode = ScanMode::true_surface;
  EXPECT_EQ(simulate_scan(s, o).data, s.surface.data);
  o.mode = ScanMode::contact;
  const HeightMap contact = simulate_scan(s, o);
  EXPECT_EQ(contact.data, dilate(s.surface, o.tip).data);
  EXPECT_EQ(contact.metadata.at("telenano.mode"), "contact");
  // Tapping: the tip grown by the interaction shell d, i.e. apex R + d.
  o.mode = ScanMode::tapping;
  o.tapping_interaction_m = 2e-9;
  const HeightMap tapping = simulate_scan(s, o);
  EXPECT_EQ(tapping.data, dilate(s.surface, TipShape::cone(20, 30e-9 + 2e-9)).data);
  // A blunter tip never images lower, and a flat stays at 0.
  for (std::size_t i = 0; i < contact.data.size(); ++i) ASSERT_GE(tapping.data[i], contact.data[i]);
  EXPECT_EQ(tapping.at(0, 0), 0.0);
}

TEST(AfmImaging, NoiseIsSeededGaussianOfTheGivenSigma) {
  core::HeightMap flat(256, 256, 1e-6, 1e-6);
  ScanOptions o;
  o.noise_m = 0.5e-9;
  o.seed = 42;
  const HeightMap a = simulate_scan(flat, o), b = simulate_scan(flat, o);
  EXPECT_EQ(a.data, b.data);
  // 65536 samples: the RMS estimates σ to ~0.3% (1/√(2N)); allow 2%.
  EXPECT_NEAR(core::stats(a).rms, 0.5e-9, 0.01e-9);
  EXPECT_NEAR(core::stats(a).mean, 0, 0.02e-9);  // σ/√N = 0.002 nm; allow 10x
  o.seed = 43;
  EXPECT_GT(max_abs_difference(simulate_scan(flat, o), a), 0);
}

TEST(AfmImaging, LineOffsetsShiftWholeRows) {
  core::HeightMap flat(64, 400, 1e-6, 1e-6);
  ScanOptions o;
  o.line_offset_m = 1e-9;
  const HeightMap image = simulate_scan(flat, o);
  std::vector<double> offsets;
  for (int r = 0; r < image.yres; ++r) {
    for (int c = 1; c < image.xres; ++c) ASSERT_EQ(image.at(c, r), image.at(0, r));
    offsets.push_back(image.at(0, r));
  }
  double sum2 = 0;
  for (double v : offsets) sum2 += v * v;
  // 400 rows estimate σ to ~3.5%; allow 15%.
  EXPECT_NEAR(std::sqrt(sum2 / double(offsets.size())), 1e-9, 0.15e-9);
  // Row-median levelling removes them entirely.
  core::HeightMap levelled = image;
  core::level_rows_median(levelled);
  EXPECT_LT(core::stats(levelled).rms, 1e-20);
}

TEST(AfmImaging, DriftMovesFeaturesLinearlyInTime) {
  // Grating lines run down the rows; a lateral drift over the frame tilts
  // them: the last row sees them shifted by (almost) the whole drift.
  SampleSpec spec = default_spec(SampleKind::grating);
  spec.xres = 256, spec.yres = 64;
  const VirtualSample g = make_sample(spec);
  ScanOptions o;
  o.mode = ScanMode::true_surface;
  o.drift_x_m = 0.5e-6;
  o.drift_z_m = 10e-9;
  const HeightMap image = simulate_scan(g, o);
  auto first_rise = [](const HeightMap& m, int row) {
    for (int c = 1; c < m.xres; ++c)
      if (m.at(c, row) - m.at(c - 1, row) > 100e-9) return m.x_of_col(c);
    return -1.0;
  };
  const double shift_top = first_rise(image, 0) - first_rise(g.surface, 0);
  const double shift_bottom = first_rise(image, 63) - first_rise(g.surface, 63);
  EXPECT_NEAR(shift_top, 0, g.surface.dx_m());
  EXPECT_NEAR(shift_bottom, o.drift_x_m * (63.5 / 64), 2 * g.surface.dx_m());
  // Vertical drift: +τ·drift_z, from ~0 at the first pixel to ~drift_z at
  // the last (τ = (r + (c + ½)/xres)/yres).
  core::HeightMap flat(256, 64, 1e-6, 1e-6);
  const HeightMap z_drift = simulate_scan(flat, o);
  EXPECT_NEAR(z_drift.at(0, 0), 10e-9 * 0.5 / (256.0 * 64), 1e-20);
  EXPECT_NEAR(z_drift.at(255, 63), 10e-9 * (1 - 0.5 / (256.0 * 64)), 1e-20);
}

TEST(AfmImaging, BadOptionsAreRefused) {
  core::HeightMap flat(8, 8, 1e-6, 1e-6);
  ScanOptions o;
  o.noise_m = -1;
  EXPECT_THROW(simulate_scan(flat, o), InputError);
  o = ScanOptions{};
  o.tip = TipShape::cone(95, 10e-9);
  EXPECT_THROW(simulate_scan(flat, o), InputError);
  o.tip = TipShape::sphere(0);
  EXPECT_THROW(simulate_scan(flat, o), InputError);
  flat.data[3] = std::nan("");
  EXPECT_THROW(dilate(flat, TipShape::sphere(1e-8)), InputError);
}
