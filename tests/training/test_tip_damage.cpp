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
// = p0 (0.1466667 + 0.5042257) = 0.6508923 p0; at the normal limit (8 GPa)
// 5.20714 GPa against sigma_f = 7 GPa: ratio 0.743877. At mu = 0.6 the factor
// is 0.1466667 + 1.0084513 = 1.1551180; at 0.9 of the limit p0 = 8 GPa 0.9^(1/3)
// = 7.723915 GPa, sigma_t = 8.922033 GPa, ratio 1.274576 > 1: lateral.
TEST(TipDamage, LateralForceAddsTheTrailingEdgeTension) {
  const TipDamageModel tip(silicon(), 20e-9, 50e9, 0.28);
  const double P = tip.normal_limit_N();
  const DamageCheck a = tip.check({P, 0.3 * P});
  EXPECT_NEAR(a.trailing_tension_Pa, 0.6508923 * 8e9, 1e3);
  EXPECT_NEAR(a.lateral_ratio, 0.743877, 1e-6);
  const DamageCheck b = tip.check({0.9 * P, 0.6 * 0.9 * P});
  EXPECT_TRUE(b.damaging());
  EXPECT_STREQ(b.kind(), "lateral");
  EXPECT_NEAR(b.lateral_ratio, 1.274576, 1e-6);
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
