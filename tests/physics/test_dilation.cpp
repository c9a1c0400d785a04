// Exact tip–sample dilation (ERRATA.md "AFM imaging"): equal to the brute-force
// maximum, I ≥ S, flats image flat, the analytic sphere-on-flat profile, and
// the cone's side on a step edge.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "physics/core/seeded_random.hpp"
#include "physics/imaging/dilation.hpp"
#include "physics/imaging/virtual_sample.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

// The definition, literally: every sample of the map against every pixel
// (T tabulated once over all offsets the map can have).
HeightMap brute_force_dilate(const HeightMap& s, const TipShape& tip) {
  const int w = 2 * s.xres - 1;
  std::vector<double> t(std::size_t(w) * (2 * s.yres - 1));
  for (int j = 1 - s.yres; j < s.yres; ++j)
    for (int i = 1 - s.xres; i < s.xres; ++i)
      t[std::size_t(j + s.yres - 1) * w + std::size_t(i + s.xres - 1)] = tip.height_at(std::hypot(i * s.dx_m(), j * s.dy_m()));
  HeightMap out = s;
  for (int r = 0; r < s.yres; ++r)
    for (int c = 0; c < s.xres; ++c) {
      double best = -std::numeric_limits<double>::infinity();
      for (int v = 0; v < s.yres; ++v)
        for (int u = 0; u < s.xres; ++u) {
          const double tv = t[std::size_t(v - r + s.yres - 1) * w + std::size_t(u - c + s.xres - 1)];
          if (std::isfinite(tv)) best = std::max(best, s.at(u, v) - tv);
        }
      out.at(c, r) = best;
    }
  return out;
}

// A rough random surface: smooth bumps plus pixel noise, heights ~ 100 nm.
HeightMap rough_surface(int nx, int ny, double xreal, double yreal, std::uint64_t seed) {
  HeightMap m(nx, ny, xreal, yreal);
  SeededRandom rng(seed);
  for (int k = 0; k < 6; ++k) {
    const double x0 = rng.uniform(0, xreal), y0 = rng.uniform(0, yreal), h = rng.uniform(-50e-9, 100e-9);
    const double w = rng.uniform(0.05, 0.2) * xreal;
    for (int r = 0; r < ny; ++r)
      for (int c = 0; c < nx; ++c)
        m.at(c, r) += h * std::exp(-(std::pow(m.x_of_col(c) - x0, 2) + std::pow(m.y_of_row(r) - y0, 2)) / (w * w));
  }
  for (double& z : m.data) z += 5e-9 * rng.gaussian();
  return m;
}

void expect_same(const HeightMap& a, const HeightMap& b) {
  ASSERT_EQ(a.data.size(), b.data.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) differing += a.data[i] != b.data[i];
  EXPECT_EQ(differing, 0u) << "samples differing from the brute-force maximum";
}

}  // namespace

TEST(Dilation, EqualsBruteForceExactly) {
  // Odd sizes (partial 8x8 blocks), non-square pixels, tips whose footprint
  // spans a few pixels to the whole map.
  const HeightMap rough = rough_surface(45, 37, 1e-6, 0.8e-6, 7);
  for (const TipShape& tip : {TipShape::sphere(30e-9), TipShape::sphere(150e-9), TipShape::cone(20, 10e-9),
                              TipShape::cone(45, 40e-9)})
    expect_same(dilate(rough, tip), brute_force_dilate(rough, tip));

  SampleSpec spec = default_spec(SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 3e-6;
  spec.xres = 41, spec.yres = 33;
  spec.count = 3, spec.radii_m = {0.5e-6, 0.242e-6};
  const VirtualSample particles = make_sample(spec);
  for (const TipShape& tip : {TipShape::sphere(100e-9), TipShape::cone(15, 30e-9)})
    expect_same(dilate(particles.surface, tip), brute_force_dilate(particles.surface, tip));

  // Several 64x64 super-blocks, a cone whose footprint spans most of the map.
  spec.xreal_m = 6e-6, spec.yreal_m = 3e-6;
  spec.xres = 150, spec.yres = 75;
  spec.count = 5, spec.radii_m = {0.6e-6, 0.3e-6, 0.1e-6};
  const VirtualSample wide = make_sample(spec);
  for (const TipShape& tip : {TipShape::cone(40, 20e-9), TipShape::sphere(0.3e-6)})
    expect_same(dilate(wide.surface, tip), brute_force_dilate(wide.surface, tip));
}

TEST(Dilation, KnownPlaneChangesOnlyRounding) {
  // A tilted sample dilated with and without its plane declared: the sheared
  // tip gives the same maximum up to rounding (1e-15 m on ~1e-6 m heights).
  SampleSpec spec = default_spec(SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 3e-6;
  spec.xres = spec.yres = 40;
  spec.count = 2, spec.radii_m = {0.4e-6};
  spec.tilt_x_deg = 4, spec.tilt_y_deg = -2.5;
  const VirtualSample s = make_sample(spec);
  const TipShape tip = TipShape::cone(20, 20e-9);
  const HeightMap with_plane = dilate(s.surface, tip, s.substrate);
  const HeightMap brute = brute_force_dilate(s.surface, tip);
  for (std::size_t i = 0; i < brute.data.size(); ++i) ASSERT_NEAR(with_plane.data[i], brute.data[i], 1e-15) << i;
}

TEST(Dilation, ImageIsNeverBelowTheSurface) {
  const HeightMap rough = rough_surface(64, 64, 2e-6, 2e-6, 11);
  const HeightMap image = dilate(rough, TipShape::cone(25, 20e-9));
  for (std::size_t i = 0; i < rough.data.size(); ++i) EXPECT_GE(image.data[i], rough.data[i]);
}

TEST(Dilation, FlatImagesFlat) {
  core::HeightMap flat(100, 80, 2e-6, 1.6e-6);
  for (double& z : flat.data) z = 3e-9;
  for (const TipShape& tip : {TipShape::sphere(30e-9), TipShape::cone(20, 10e-9)}) {
    const HeightMap image = dilate(flat, tip);
    for (double z : image.data) ASSERT_EQ(z, 3e-9);
  }
  // A tilted flat images as the same plane raised by a constant: the tip
  // touches it off its apex. For a sphere the raise is R(1/cos θ − 1) when
  // the touching point falls on a pixel; on the grid it is at most that.
  SampleSpec spec = default_spec(SampleKind::flat);
  spec.xres = spec.yres = 64;
  spec.xreal_m = spec.yreal_m = 1e-6;
  spec.tilt_x_deg = 10;
  const VirtualSample tilted = make_sample(spec);
  const double R = 100e-9;
  const HeightMap image = dilate(tilted.surface, TipShape::sphere(R), tilted.substrate);
  const double raise = image.at(32, 32) - tilted.surface.at(32, 32);
  EXPECT_GT(raise, 0);
  EXPECT_LE(raise, R * (1 / std::cos(10 * std::numbers::pi / 180) - 1) + 1e-15);
  // Away from the right edge (uphill, where the touching point would lie
  // beyond the map) the raise is the same everywhere, to rounding.
  for (int r = 0; r < 64; ++r)
    for (int c = 0; c < 60; ++c) ASSERT_NEAR(image.at(c, r) - tilted.surface.at(c, r), raise, 1e-16);
}

TEST(Dilation, SphereOnFlatMatchesTheAnalyticProfile) {
  // A sphere of radius r on a flat, imaged by a spherical tip of radius R:
  // I(x) = r + √((R + r)² − x²) − R where that is above the flat, 0 beyond
  // (ERRATA.md), with x the lateral distance from the sphere's centre.
  const double r = 200e-9, R = 30e-9;
  core::HeightMap flat(400, 400, 1e-6, 1e-6);
  const double xc = 0.5e-6 + 0.3 * flat.dx_m(), yc = 0.5e-6 - 0.2 * flat.dy_m();  // off the pixel grid
  for (int row = 0; row < flat.yres; ++row)
    for (int c = 0; c < flat.xres; ++c) {
      const double d2 = std::pow(flat.x_of_col(c) - xc, 2) + std::pow(flat.y_of_row(row) - yc, 2);
      flat.at(c, row) = d2 <= r * r ? r + std::sqrt(r * r - d2) : 0.0;
    }
  const HeightMap image = dilate(flat, TipShape::sphere(R));

  // Tolerance. The discrete maximum runs over pixel offsets only, a subset of
  // the continuous ones, so it is never above the analytic value (beyond
  // rounding). At the continuous optimum the gradient of S(p+v) − T(v) is
  // zero, so the nearest pixel offset (at most δ = half a pixel diagonal
  // away) loses at most ½·κ·δ², κ the largest sum of the two surfaces'
  // curvatures at the contact. The contact lies at lateral distance
  // x·r/(R+r) from the sphere's axis and x·R/(R+r) from the tip's, and a
  // height function √(ρ² − a²) has curvature ρ²/(ρ² − a²)^{3/2}; it grows
  // without bound at the spheres' equators, so the two-sided check runs where
  // the tip touches within 0.8 R of its axis, x ≤ 0.8 (R + r). Beyond, the
  // image must still stay at or below the analytic value, and it is exactly
  // flat past x = R + r, where the tip cannot reach the sphere. (For R < r
  // the profile stops at r − R > 0 at x = R + r: the bare ball hangs on the
  // sphere's equator.)
  const double x_fit = 0.8 * (R + r);
  auto curvature = [](double rho, double a) { return rho * rho / std::pow(rho * rho - a * a, 1.5); };
  const double kappa = curvature(r, x_fit * r / (R + r)) + curvature(R, x_fit * R / (R + r));
  const double delta = 0.5 * std::hypot(image.dx_m(), image.dy_m());
  const double tolerance = 0.5 * kappa * delta * delta;  // ≈ 0.28 nm here, for 2.5 nm pixels
  EXPECT_LT(tolerance, 0.3e-9);

  double worst = 0;
  for (int row = 0; row < image.yres; ++row)
    for (int c = 0; c < image.xres; ++c) {
      const double x = std::hypot(image.x_of_col(c) - xc, image.y_of_row(row) - yc);
      const double analytic = x <= R + r ? std::max(0.0, r + std::sqrt((R + r) * (R + r) - x * x) - R) : 0.0;
      const double z = image.at(c, row);
      if (x > R + r) {
        ASSERT_EQ(z, 0.0) << "at x = " << x;
        continue;
      }
      ASSERT_LE(z, analytic + 1e-18) << "at x = " << x;
      if (x <= x_fit) {
        ASSERT_GE(z, analytic - tolerance) << "at x = " << x;
        worst = std::max(worst, analytic - z);
      }
    }
  std::cout << "sphere-on-flat: worst deviation " << worst * 1e9 << " nm within x <= " << x_fit * 1e9
            << " nm (bound " << tolerance * 1e9 << " nm, pixel " << image.dx_m() * 1e9 << " nm)\n";
  // The image is wider than the sphere (the tip's broadening).
  const int c_beyond = int((xc + r + 0.5 * R) / image.dx_m());
  EXPECT_GT(image.at(c_beyond, int(yc / image.dy_m())), r - R) << "no broadening beyond the sphere's edge";
}

TEST(Dilation, ConeSideOnAStepEdgeIsExact) {
  // A vertical step of height H: beside it the tip hangs on the corner, so
  // I = max(0, H − T(d)) with d the distance to the last pixel of the top.
  // The corner is a pixel, so this holds exactly (to rounding).
  const double H = 480e-9;
  core::HeightMap step(200, 16, 2e-6, 0.16e-6);
  for (int r = 0; r < step.yres; ++r)
    for (int c = 0; c < 100; ++c) step.at(c, r) = H;
  for (const TipShape& tip : {TipShape::cone(20, 30e-9), TipShape::cone(35, 10e-9), TipShape::sphere(300e-9)}) {
    const HeightMap image = dilate(step, tip);
    for (int c = 100; c < 200; ++c) {
      const double d = (c - 99) * step.dx_m();
      const double expected = std::max(0.0, H - tip.height_at(d));
      ASSERT_NEAR(image.at(c, 8), expected, 1e-15) << tip.describe() << " at d = " << d;
    }
    // The cone's side shows as a slope of cot ψ in the image.
    if (tip.kind == TipShape::Kind::cone) {
      const double slope = (image.at(110, 8) - image.at(111, 8)) / step.dx_m();
      EXPECT_NEAR(slope, 1 / std::tan(tip.half_angle_deg * std::numbers::pi / 180), 1e-6);
    }
  }
}

TEST(TipShape, HeightsAreTangentBlended) {
  const TipShape cone = TipShape::cone(20, 30e-9);
  EXPECT_EQ(cone.height_at(0), 0);
  const double psi = 20 * std::numbers::pi / 180, r0 = 30e-9 * std::cos(psi);
  // Continuous value and slope at the tangent circle: one-sided differences
  // over h = 1e-14 m (the apex curvature 1/(R sin³ψ) shifts them by ~1e-5).
  const double cot = 1 / std::tan(psi), h = 1e-14;
  EXPECT_NEAR(cone.height_at(r0 - h), cone.height_at(r0 + h), 2 * h * cot * 1.001);
  const double inner = (cone.height_at(r0 - h) - cone.height_at(r0 - 2 * h)) / h;
  const double outer = (cone.height_at(r0 + 2 * h) - cone.height_at(r0 + h)) / h;
  EXPECT_NEAR(inner, cot, 1e-4);
  EXPECT_NEAR(outer, cot, 1e-4);
  EXPECT_TRUE(std::isinf(TipShape::sphere(30e-9).height_at(31e-9)));
  EXPECT_NEAR(TipShape::sphere(30e-9).height_at(30e-9), 30e-9, 1e-20);
}
