// Virtual samples: each kind's defining geometry, seeded layouts, no overlaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/imaging/virtual_sample.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

std::set<double> distinct_values(const HeightMap& m) { return {m.data.begin(), m.data.end()}; }

void expect_no_overlap_and_inside(const std::vector<Particle>& ps, double xreal, double yreal) {
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_GE(ps[i].x_m - ps[i].radius_m, 0);
    EXPECT_LE(ps[i].x_m + ps[i].radius_m, xreal);
    EXPECT_GE(ps[i].y_m - ps[i].radius_m, 0);
    EXPECT_LE(ps[i].y_m + ps[i].radius_m, yreal);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE(std::hypot(ps[i].x_m - ps[j].x_m, ps[i].y_m - ps[j].y_m), ps[i].radius_m + ps[j].radius_m)
          << "particles " << i << " and " << j << " overlap";
  }
}

}  // namespace

TEST(VirtualSample, KindNamesRoundTrip) {
  for (SampleKind k : {SampleKind::flat, SampleKind::particles, SampleKind::grating, SampleKind::digit,
                       SampleKind::qdots, SampleKind::mica})
    EXPECT_EQ(parse_sample_kind(sample_kind_name(k)), k);
  EXPECT_FALSE(parse_sample_kind("sponge"));
  EXPECT_EQ(sample_kind_list(), "flat|particles|grating|digit|qdots|mica");
}

TEST(VirtualSample, FlatIsFlatAndTiltIsThePlaneAsked) {
  EXPECT_EQ(distinct_values(make_sample(default_spec(SampleKind::flat)).surface), std::set<double>{0.0});
  SampleSpec spec = default_spec(SampleKind::flat);
  spec.tilt_x_deg = 2, spec.tilt_y_deg = -1;
  const VirtualSample s = make_sample(spec);
  const Plane p = fit_plane(s.surface);
  // Least squares recovers the plane to rounding (heights ~ 1e-7 m).
  EXPECT_NEAR(p.bx, std::tan(2 * std::numbers::pi / 180), 1e-12);
  EXPECT_NEAR(p.by, std::tan(-1 * std::numbers::pi / 180), 1e-12);
  EXPECT_NEAR(stats(s.surface).mean, 0, 1e-18);  // tilted about the image centre
  EXPECT_NEAR(s.substrate.bx, p.bx, 1e-12);
  EXPECT_NEAR(s.substrate.by, p.by, 1e-12);
  EXPECT_NEAR(s.substrate.a, p.a, 1e-17);
}

TEST(VirtualSample, ParticlesAreSpheresOnTheFlat) {
  const SampleSpec spec = default_spec(SampleKind::particles);
  const VirtualSample s = make_sample(spec);
  ASSERT_EQ(s.particles.size(), 6u);  // two of each thesis size
  std::multiset<double> radii;
  for (const Particle& p : s.particles) radii.insert(p.radius_m);
  EXPECT_EQ(radii, (std::multiset<double>{0.242e-6, 0.242e-6, 0.5e-6, 0.5e-6, 1e-6, 1e-6}));
  expect_no_overlap_and_inside(s.particles, spec.xreal_m, spec.yreal_m);
  for (const Particle& p : s.particles) {
    EXPECT_EQ(p.z_m, p.radius_m);  // resting on z = 0
    // Top of the sphere at the nearest pixel: 2r less the cap drop over the
    // pixel centre's distance d from the particle's centre: r + √(r² − d²).
    const int c = int(p.x_m / s.surface.dx_m()), r = int(p.y_m / s.surface.dy_m());
    const double d = std::hypot(s.surface.x_of_col(c) - p.x_m, s.surface.y_of_row(r) - p.y_m);
    EXPECT_LE(d, 0.5 * std::hypot(s.surface.dx_m(), s.surface.dy_m()) + 1e-15);
    EXPECT_NEAR(s.surface.at(c, r), p.radius_m + std::sqrt(p.radius_m * p.radius_m - d * d), 1e-18);
    EXPECT_NEAR(s.surface.at(c, r), 2 * p.radius_m, d * d / p.radius_m);  // ≈ 2r
  }
  EXPECT_NEAR(stats(s.surface).max, 2e-6, 1e-9);  // the largest particle, 2 µm high
  EXPECT_EQ(stats(s.surface).min, 0);
}

TEST(VirtualSample, LayoutsAreSeededAndNeverOverlap) {
  SampleSpec spec = default_spec(SampleKind::particles);
  spec.count = 60, spec.radii_m = {0.3e-6, 0.1e-6, 50e-9};
  const VirtualSample a = make_sample(spec), b = make_sample(spec);
  ASSERT_EQ(a.particles.size(), 60u);
  EXPECT_EQ(a.surface.data, b.surface.data);
  for (std::size_t i = 0; i < a.particles.size(); ++i) EXPECT_EQ(a.particles[i].x_m, b.particles[i].x_m);
  expect_no_overlap_and_inside(a.particles, spec.xreal_m, spec.yreal_m);
  spec.seed = 2;
  const VirtualSample c = make_sample(spec);
  EXPECT_NE(a.particles[0].x_m, c.particles[0].x_m);
  // An impossible packing is refused, not looped on.
  spec.count = 200, spec.radii_m = {1e-6};
  EXPECT_THROW(make_sample(spec), InputError);
}

TEST(VirtualSample, ExplicitPlacementsAreCheckedAndKept) {
  SampleSpec spec = default_spec(SampleKind::particles);
  spec.placements = {{2e-6, 3e-6, 1e-6}, {4e-6, 3e-6, 1e-6}};  // touching is allowed
  const VirtualSample s = make_sample(spec);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[1].x_m, 4e-6);
  EXPECT_EQ(s.particles[1].y_m, 3e-6);
  spec.placements = {{2e-6, 3e-6, 1e-6}, {3.5e-6, 3e-6, 1e-6}};
  EXPECT_THROW(make_sample(spec), InputError);  // overlapping
  spec.placements = {{12e-6, 3e-6, 1e-6}};
  EXPECT_THROW(make_sample(spec), InputError);  // outside the image
  SampleSpec grating = default_spec(SampleKind::grating);
  grating.placements = {{2e-6, 3e-6, 1e-6}};
  EXPECT_THROW(make_sample(grating), InputError);  // a grating takes no particles
}

TEST(VirtualSample, GratingHas480nmSteps) {
  const SampleSpec spec = default_spec(SampleKind::grating);
  const VirtualSample s = make_sample(spec);
  EXPECT_EQ(distinct_values(s.surface), (std::set<double>{0.0, 480e-9}));
  // Rising edges one pitch (3 µm) apart and lines half a pitch wide, to a
  // pixel; every row the same (the lines run down the rows).
  std::vector<double> rising, falling;
  for (int c = 1; c < s.surface.xres; ++c) {
    if (s.surface.at(c, 7) > s.surface.at(c - 1, 7)) rising.push_back(s.surface.x_of_col(c));
    if (s.surface.at(c, 7) < s.surface.at(c - 1, 7)) falling.push_back(s.surface.x_of_col(c));
  }
  ASSERT_GE(rising.size(), 3u);
  ASSERT_GE(falling.size(), 3u);
  for (std::size_t i = 1; i < rising.size(); ++i)
    EXPECT_NEAR(rising[i] - rising[i - 1], spec.grating_pitch_m, s.surface.dx_m());
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(falling[i] - rising[i], spec.grating_duty * spec.grating_pitch_m, s.surface.dx_m());
  for (int r = 0; r < s.surface.yres; ++r) ASSERT_EQ(s.surface.at(100, r), s.surface.at(100, 0));
}

TEST(VirtualSample, DigitIsEtched200nmDeep) {
  const VirtualSample four = make_sample(default_spec(SampleKind::digit));
  EXPECT_EQ(four.surface.xreal_m, 8e-6);
  EXPECT_EQ(distinct_values(four.surface), (std::set<double>{-0.2e-6, 0.0}));
  SampleSpec spec = default_spec(SampleKind::digit);
  spec.digit = 3;
  const VirtualSample three = make_sample(spec);
  EXPECT_NE(three.surface.data, four.surface.data);
  // Shapes: the '4' has its long vertical stroke right of centre down to the
  // bottom, and nothing at the bottom-left; the '3' has its bottom bar there.
  const HeightMap& f = four.surface;
  auto etched = [](const HeightMap& m, double u, double v) {  // glyph units, as in virtual_sample.cpp
    const double h = 0.7 * m.xreal_m;
    return m.at(int((0.5 * m.xreal_m + (u - 0.3) * h) / m.dx_m()), int((0.5 * m.yreal_m + (v - 0.5) * h) / m.dy_m())) <
           0;
  };
  EXPECT_TRUE(etched(f, 0.45, 0.95));
  EXPECT_FALSE(etched(f, 0.05, 1.0));
  EXPECT_TRUE(etched(three.surface, 0.05, 1.0));
  EXPECT_FALSE(etched(three.surface, 0.0, 0.75));  // a '3' is open on the left
  spec.digit = 12;
  EXPECT_THROW(make_sample(spec), InputError);
}

TEST(VirtualSample, QuantumDotsAreTenNanometreLenses) {
  const SampleSpec spec = default_spec(SampleKind::qdots);
  const VirtualSample s = make_sample(spec);
  ASSERT_EQ(s.dots.size(), 12u);
  EXPECT_TRUE(s.particles.empty());
  for (const QuantumDot& d : s.dots) {
    EXPECT_EQ(2 * d.base_radius_m, 12e-9);
    EXPECT_NEAR(d.height_m, 4e-9, 1e-18);
  }
  // The tallest sample is at most a dot's height and within a pixel's cap
  // drop of it.
  EXPECT_LE(stats(s.surface).max, 4e-9 + 1e-18);
  EXPECT_GT(stats(s.surface).max, 3.8e-9);
}

TEST(VirtualSample, MicaLatticeHasThePeriod) {
  const SampleSpec spec = default_spec(SampleKind::mica);
  const VirtualSample s = make_sample(spec);
  const HeightStats st = stats(s.surface);
  EXPECT_GE(st.min, 0);
  EXPECT_LE(st.max, spec.mica_corrugation_m + 1e-24);
  EXPECT_GT(st.max - st.min, 0.9 * spec.mica_corrugation_m);
  // Power of the rows at spatial frequency f (a direct Fourier sum along
  // every 16th row): the lattice has one vector along x, so the rows are periodic
  // with the lattice constant; find the strongest frequency between 1/(2a)
  // and 2/a in steps of 0.1% and compare.
  auto power = [&](double f) {
    double sum = 0;  // incoherent over rows: each row's phase differs
    for (int r = 0; r < s.surface.yres; r += 16) {
      double re = 0, im = 0;
      for (int c = 0; c < s.surface.xres; ++c) {
        const double phase = 2 * std::numbers::pi * f * s.surface.x_of_col(c), z = s.surface.at(c, r) - st.mean;
        re += z * std::cos(phase);
        im += z * std::sin(phase);
      }
      sum += re * re + im * im;
    }
    return sum;
  };
  double best_f = 0, best_p = -1;
  for (double f = 0.5 / spec.mica_period_m; f < 2 / spec.mica_period_m; f *= 1.001)
    if (double p = power(f); p > best_p) best_p = p, best_f = f;
  // Frequency resolution of an 8 nm window is 1/8 nm⁻¹, a sixteenth of 1/a.
  EXPECT_NEAR(1 / best_f, spec.mica_period_m, 0.01 * spec.mica_period_m);
}

TEST(VirtualSample, DefaultsAreTheThesisScales) {
  EXPECT_EQ(default_spec(SampleKind::digit).xreal_m, 8e-6);   // Fig. 3.7
  EXPECT_EQ(default_spec(SampleKind::mica).xreal_m, 8e-9);    // Fig. 3.8
  EXPECT_EQ(default_spec(SampleKind::qdots).xreal_m, 150e-9); // Fig. 4.5
  EXPECT_EQ(default_spec(SampleKind::grating).grating_step_m, 480e-9);
  EXPECT_EQ(default_tip_radius_m(SampleKind::particles), 30e-9);
  SampleSpec bad = default_spec(SampleKind::flat);
  bad.xres = 1;
  EXPECT_THROW(make_sample(bad), InputError);
}
