// HeightMap operations against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"

using namespace telenano;
using namespace telenano::core;

namespace {
// 40x30 map over 4 µm x 3 µm with z = a + bx·x + by·y (metres).
HeightMap tilted_plane(double a, double bx, double by) {
  HeightMap m(40, 30, 4e-6, 3e-6);
  m.xoff_m = 1e-6;
  for (int r = 0; r < m.yres; ++r)
    for (int c = 0; c < m.xres; ++c) m.at(c, r) = a + bx * m.x_of_col(c) + by * m.y_of_row(r);
  return m;
}
}  // namespace

TEST(HeightMapOps, StatsOfKnownValues) {
  HeightMap m(2, 2, 1.0, 1.0);
  m.data = {1, 2, 3, 4};
  const auto s = stats(m);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  // Population RMS about the mean: sqrt((2.25+0.25+0.25+2.25)/4).
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(1.25));
  EXPECT_EQ(s.non_finite, 0u);
}

TEST(HeightMapOps, StatsSkipAndCountNonFinite) {
  HeightMap m(3, 1, 1.0, 1.0);
  m.data = {1, NAN, 3};
  const auto s = stats(m);
  EXPECT_EQ(s.non_finite, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 2);
}

TEST(HeightMapOps, PlaneFitRecoversCoefficients) {
  // Slopes of 1e-3 and -2e-3 on a 5 nm offset: exact data, so the fit is
  // exact up to rounding (relative 1e-9 leaves room for the normal equations).
  HeightMap m = tilted_plane(5e-9, 1e-3, -2e-3);
  const Plane p = fit_plane(m);
  EXPECT_NEAR(p.bx, 1e-3, 1e-12);
  EXPECT_NEAR(p.by, -2e-3, 1e-12);
  EXPECT_NEAR(p.a, 5e-9, 1e-17);
  level_plane(m);
  EXPECT_LT(stats(m).rms, 1e-18);
}

TEST(HeightMapOps, RowMedianRemovesLineOffsets) {
  HeightMap m(5, 3, 1.0, 1.0);
  m.data = {1, 1, 9, 1, 1,    // median 1
            5, 6, 7, 8, 100,  // median 7
            0, 0, 0, 0, 0};
  level_rows_median(m);
  EXPECT_DOUBLE_EQ(m.at(2, 0), 8);
  EXPECT_DOUBLE_EQ(m.at(0, 1), -2);
  EXPECT_DOUBLE_EQ(m.at(2, 1), 0);
  EXPECT_DOUBLE_EQ(m.at(4, 2), 0);
}

TEST(HeightMapOps, NormalizedSpansZeroToOne) {
  HeightMap m = tilted_plane(0, 1e-3, 0);
  const HeightMap n = normalized(m);
  const auto s = stats(n);
  EXPECT_DOUBLE_EQ(s.min, 0);
  EXPECT_DOUBLE_EQ(s.max, 1);
  // Linear in x: the middle column pair averages to 0.5.
  EXPECT_NEAR(0.5 * (n.at(19, 0) + n.at(20, 0)), 0.5, 1e-12);
}

TEST(HeightMapOps, CropKeepsPhysicalPositions) {
  HeightMap m = tilted_plane(0, 1, 1);
  const HeightMap c = crop(m, 10, 5, 20, 10);
  EXPECT_EQ(c.xres, 20);
  EXPECT_DOUBLE_EQ(c.xreal_m, 2e-6);
  EXPECT_DOUBLE_EQ(c.x_of_col(0), m.x_of_col(10));
  EXPECT_DOUBLE_EQ(c.y_of_row(0), m.y_of_row(5));
  EXPECT_DOUBLE_EQ(c.at(0, 0), m.at(10, 5));
  EXPECT_THROW(crop(m, 30, 0, 20, 10), InputError);
}

TEST(HeightMapOps, BilinearResampleIsExactOnPlanes) {
  // Bilinear interpolation reproduces a plane exactly inside the sample
  // centres; the border rows clamp, so compare the interior only.
  HeightMap m = tilted_plane(1e-9, 2e-3, 3e-3);
  const HeightMap r = resample_bilinear(m, 79, 59);
  for (int row = 2; row < r.yres - 2; ++row)
    for (int col = 2; col < r.xres - 2; ++col)
      EXPECT_NEAR(r.at(col, row), 1e-9 + 2e-3 * r.x_of_col(col) + 3e-3 * r.y_of_row(row), 1e-18);
}

TEST(HeightMapOps, LineProfileFollowsTheLine) {
  HeightMap m = tilted_plane(0, 1e-3, 0);
  const auto p = line_profile(m, 1.5e-6, 1e-6, 4.5e-6, 1e-6, 31);
  ASSERT_EQ(p.size(), 31u);
  EXPECT_DOUBLE_EQ(p.back().s_m, 3e-6);
  for (const auto& q : p) EXPECT_NEAR(q.z, 1e-3 * q.x_m, 1e-18);
}

// Issue 13's `do profile nan nan nan nan`: a non-finite point has no nearest
// sample (its index would be NaN, read out of bounds), so the value is NaN;
// finite points far off the map clamp to its edge as before.
TEST(HeightMapOps, SamplingANonFinitePointGivesNaNNotARead) {
  const HeightMap m = tilted_plane(0, 1e-3, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(sample_bilinear(m, nan, 1e-6)));
  EXPECT_TRUE(std::isnan(sample_bilinear(m, 1e-6, nan)));
  EXPECT_TRUE(std::isnan(sample_bilinear(m, inf, 1e-6)));
  EXPECT_TRUE(std::isnan(sample_bilinear(HeightMap{}, 0, 0)));
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 1e308, 1e-6), sample_bilinear(m, m.x_of_col(m.xres - 1), 1e-6));
  const auto p = line_profile(m, nan, nan, nan, nan, 5);
  ASSERT_EQ(p.size(), 5u);
  for (const auto& q : p) EXPECT_TRUE(std::isnan(q.z));
}
