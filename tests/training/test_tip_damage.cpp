// The tip-damage model (app/training/tip_damage.hpp) against hand-computed
// Hertz numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "app/training/tip_damage.hpp"

using namespace telenano::training;

namespace {
TipMaterial silicon() {
  TipMaterial m;
  m.name = "silicon";
  m.yield_strength_Pa = 5e9;
  m.fracture_strength_Pa = 7e9;
  return m;
}
}  // namespace

// R = 20 nm, E* = 50 GPa, Y = 5 GPa: first yield at p0 = 1.60 Y = 8 GPa, at
// the load P = pi^3 R^2 p0^3 / (6 E*^2) = 31.006 * 4e-16 * 5.12e29 / 1.5e22
// = 4.2335e-7 N. There p0 = (6 P E*^2/(pi^3 R^2))^(1/3) is 8 GPa again.
TEST(TipDamage, NormalLimitIsTheHertzLoadOfFirstYield) {
  const TipDamageModel tip(silicon(), 20e-9, 50e9, 0.28);
  EXPECT_NEAR(tip.normal_limit_N(), 4.2335e-7, 1e-10);
  const DamageCheck at = tip.check({tip.normal_limit_N(), 0});
  EXPECT_NEAR(at.peak_pressure_Pa, 8e9, 1e-3);
  EXPECT_NEAR(at.normal_ratio, 1.0, 1e-12);
  EXPECT_FALSE(tip.check({0.99 * tip.normal_limit_N(), 0}).damaging());
  EXPECT_TRUE(tip.check({1.01 * tip.normal_limit_N(), 0}).damaging());
  EXPECT_STREQ(tip.check({1.01 * tip.normal_limit_N(), 0}).kind(), "normal");
  // p0 grows as P^(1/3): eight times the load, twice the pressure.
  EXPECT_NEAR(tip.check({8 * tip.normal_limit_N(), 0}).normal_ratio, 2.0, 1e-12);
}

// Friction mu = Q/P = 0.3, nu = 0.28: sigma_t = p0 [(1 - 0.56)/3 + 4.28 pi 0.3/8]
// = p0 (0.146667 + 0.504230) = 0.650897 p0; at the normal limit (8 GPa)
// 5.2072 GPa against sigma_f = 7 GPa: ratio 0.74388. At mu = 0.6 the factor is
// 0.146667 + 1.008460 = 1.155127: 9.2410 GPa, ratio 1.32014 > 1, lateral.
TEST(TipDamage, LateralForceAddsTheTrailingEdgeTension) {
  const TipDamageModel tip(silicon(), 20e-9, 50e9, 0.28);
  const double P = tip.normal_limit_N();
  const DamageCheck a = tip.check({P, 0.3 * P});
  EXPECT_NEAR(a.trailing_tension_Pa, 0.650897 * 8e9, 1e4);
  EXPECT_NEAR(a.lateral_ratio, 0.74388, 1e-5);
  const DamageCheck b = tip.check({0.9 * P, 0.6 * 0.9 * P});
  EXPECT_TRUE(b.damaging());
  EXPECT_STREQ(b.kind(), "lateral");
  EXPECT_NEAR(b.lateral_ratio, 1.155127 * 8e9 * std::cbrt(0.9) / 7e9, 1e-5);
  EXPECT_FALSE(tip.check({0, 0}).damaging());  // no contact, no stress
}

// Blunting by an overload of ratio 2: R' = R 2^(3/2) = 56.569 nm, and as the
// limit grows with R^2 the blunted tip bears 8 times the load.
TEST(TipDamage, BluntedTipBearsTheOverload) {
  TipDamageModel tip(silicon(), 20e-9, 50e9, 0.28);
  const double before = tip.normal_limit_N();
  EXPECT_NEAR(tip.blunt(2.0), 56.5685e-9, 1e-13);
  EXPECT_NEAR(tip.normal_limit_N(), 8 * before, 1e-9 * before);
  EXPECT_NEAR(tip.check({8 * before, 0}).normal_ratio, 1.0, 1e-12);
  const double r = tip.radius_m();
  EXPECT_EQ(tip.blunt(0.5), r);  // no overload: unchanged
}
