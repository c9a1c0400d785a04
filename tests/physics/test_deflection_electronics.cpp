// Deflection electronics (Eq. 3.2): the amplifier chain, its ±10 V
// saturation, and the calibration of S from a hard-surface force curve
// (Fig. 3.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/probe/deflection_electronics.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

TEST(DeflectionElectronics, Eq32ReadsBackTheDeflection) {
  DeflectionElectronicsParams p;
  p.bridge_offset_V = 2e-4;               // a mismatched bridge...
  p.offset_V = -p.gain_first * 2e-4;      // ...nulled by V_off (Eq. 3.2)
  EXPECT_NEAR(true_scale_m_per_V(p), 0.033e-6, 1e-15);  // Sec. 6.7.1's S with G1 = G2 = 100
  const double zeta = 42e-9;
  const DeflectionReading r = read_deflection(p, zeta);
  EXPECT_FALSE(r.saturated);
  // ζ = S G2 (G1 V_out + V_off) with V_out the bridge voltage.
  EXPECT_NEAR(true_scale_m_per_V(p) * p.gain_second * (p.gain_first * bridge_output_V(p, zeta) + p.offset_V), zeta,
              1e-18);
  EXPECT_NEAR(deflection_from_output_m(r.output_V, true_scale_m_per_V(p)), zeta, 1e-18);
}

TEST(DeflectionElectronics, SaturatesAtTenVoltsAndFlagsIt) {
  const DeflectionElectronicsParams p;
  const double s = true_scale_m_per_V(p);
  const DeflectionReading inside = read_deflection(p, 9.99 * s);
  EXPECT_FALSE(inside.saturated);
  EXPECT_NEAR(inside.output_V, 9.99, 1e-9);
  const DeflectionReading above = read_deflection(p, 10.5 * s);
  EXPECT_TRUE(above.saturated);
  EXPECT_EQ(above.output_V, 10.0);
  const DeflectionReading below = read_deflection(p, -12.0 * s);
  EXPECT_TRUE(below.saturated);
  EXPECT_EQ(below.output_V, -10.0);
  EXPECT_TRUE(read_deflection(p, NAN).saturated);
}

namespace {
// A hard-surface force curve: the base approaches from 50 nm above, the tip
// snaps in by adhesion, then the contact is a stiff spring k_s = 1000 k_c,
// so the deflection follows the stage as k_s/(k_c + k_s) of its travel.
struct HardCurve {
  std::vector<double> z, v;
};
HardCurve hard_curve(const DeflectionElectronicsParams& p, double noise_V, double depth_m) {
  const double k_c = 8.0, k_s = 1000.0 * k_c, adhesion_N = 5e-9;
  core::SeededRandom rng(7);
  HardCurve c;
  for (int i = 0; i <= 2000; ++i) {
    const double z = 50e-9 - i * (50e-9 + depth_m) / 2000.0;  // base gap, approaching
    // Equilibrium k_c ζ = k_s (−h) − adhesion for h = z + ζ < 0, else 0.
    double zeta = 0.0;
    if (z < 0.0) zeta = (-k_s * z - adhesion_N) / (k_c + k_s);
    c.z.push_back(z);
    c.v.push_back(read_deflection(p, zeta, noise_V * rng.gaussian()).output_V);
  }
  return c;
}
}  // namespace

TEST(DeflectionElectronics, CalibrationRecoversSFromAHardSurfaceCurve) {
  DeflectionElectronicsParams p;
  p.bridge_offset_V = -2e-5;  // the free line sits at -0.2 V (Sec. 7.5.4)
  const HardCurve c = hard_curve(p, 0.0, 200e-9);
  const ScaleCalibration cal = calibrate_scale(c.z, c.v);
  // The contact spring is 1000 k_c, so the deflection follows the stage as
  // 1000/1001 of it: S is overestimated by exactly that series compliance.
  const double expected = true_scale_m_per_V(p) * 1001.0 / 1000.0;
  EXPECT_NEAR(cal.scale_m_per_V, expected, 1e-9 * expected);
  EXPECT_NEAR(cal.zero_V, -0.2, 1e-9);
  EXPECT_LT(cal.slope_V_per_m, 0.0);  // deflection up while the base gap goes down
  EXPECT_GT(cal.points_used, 100u);
}

TEST(DeflectionElectronics, CalibrationIgnoresSaturatedPointsAndNoise) {
  const DeflectionElectronicsParams p;
  // 600 nm into the surface drives the amplifier far past +10 V.
  const HardCurve c = hard_curve(p, 0.01, 600e-9);
  const ScaleCalibration cal = calibrate_scale(c.z, c.v);
  EXPECT_GT(cal.points_saturated, 100u);
  const double expected = true_scale_m_per_V(p) * 1001.0 / 1000.0;
  // 10 mV rms noise on ~10 V of excursion over ~hundreds of points: the
  // slope is good to well under 0.5 %.
  EXPECT_NEAR(cal.scale_m_per_V, expected, 5e-3 * expected);
  EXPECT_NEAR(cal.rms_residual_V, 0.01, 0.003);
}

TEST(DeflectionElectronics, CalibrationRefusesACurveWithoutContact) {
  const DeflectionElectronicsParams p;
  std::vector<double> z, v;
  for (int i = 0; i < 100; ++i) {
    z.push_back(1e-9 * i);
    v.push_back(0.0);
  }
  EXPECT_THROW(calibrate_scale(z, v), telenano::InputError);
  EXPECT_THROW(calibrate_scale(std::vector<double>(5, 0.0), std::vector<double>(5, 0.0)), telenano::InputError);
}
