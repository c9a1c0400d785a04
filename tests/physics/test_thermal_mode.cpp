// The cantilever's thermal first mode (physics/probe/thermal_mode.hpp):
// equipartition, the first mode's share of k_B T / k_c (Butt & Jaschke
// 1995), and the same statistics whatever the step (the exact update).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "physics/probe/thermal_mode.hpp"

namespace telenano::physics {
namespace {

double variance(ThermalMode& m, double dt, int n) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double q = m.step(dt);
    s += q, s2 += q * q;
  }
  const double mean = s / n;
  return s2 / n - mean * mean;
}

TEST(ThermalMode, TheFirstModeHolds0971OfKTOverK) {
  // 12 / alpha_1^4 with alpha_1 = 1.875104 (the first root of cos a cosh a = -1).
  const double a1 = 1.875104068711961;
  EXPECT_NEAR(kFirstModeShare, 12.0 / std::pow(a1, 4), 1e-4);
  const CantileverMode mode{8.0, 150e3, 100};
  ThermalMode m(mode, 295, 11);
  EXPECT_NEAR(m.modal_stiffness_N_per_m(), 8.0 / kFirstModeShare, 1e-12);
  EXPECT_NEAR(m.variance_m2(), kFirstModeShare * kBoltzmann_J_per_K * 295 / 8.0, 1e-30);
}

TEST(ThermalMode, EquipartitionAtALoopRateAndAtOneMegahertz) {
  const CantileverMode mode{0.5, 20e3, 50};
  ThermalMode slow(mode, 300, 3), fast(mode, 300, 4);
  const double expected = kBoltzmann_J_per_K * 300 / slow.modal_stiffness_N_per_m();
  // 1 ms steps: nearly independent samples; 40000 of them give the variance
  // to sqrt(2/40000) = 0.7 %: 3 % is four sigma.
  EXPECT_NEAR(variance(slow, 1e-3, 40000) / expected, 1.0, 0.03);
  // 1 us steps resolve the oscillation (correlated over Q/(pi f) = 0.8 ms):
  // 2e6 samples are about 2500 correlation times, ~3 % spread: 10 % is three sigma.
  EXPECT_NEAR(variance(fast, 1e-6, 2000000) / expected, 1.0, 0.10);
}

TEST(ThermalMode, AContactStiffensTheModeAndQuietsIt) {
  const CantileverMode mode{8.0, 150e3, 100};
  ThermalMode m(mode, 295, 5);
  const double free = m.variance_m2();
  m.set_extra_stiffness(3 * m.modal_stiffness_N_per_m());
  EXPECT_NEAR(m.variance_m2(), free / 4, 1e-30);
  EXPECT_NEAR(variance(m, 1e-3, 40000) / (free / 4), 1.0, 0.03);
  m.set_extra_stiffness(-5);  // an attractive gradient does not soften it below k_1
  EXPECT_NEAR(m.variance_m2(), free, 1e-30);
}

}  // namespace
}  // namespace telenano::physics
