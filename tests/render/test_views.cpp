// Structural checks of the views (issue 4): each asserts a geometric fact
// about the picture that a wrong transform, scale or upload would break.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "physics/core/height_map_ops.hpp"
#include "render/camera.hpp"
#include "app/edge/png_file.hpp"
#include <cstdlib>
#include "render_fixture.hpp"

using namespace telenano;
using test::gl;

namespace {

// A map with a known pattern of heights (nm), not symmetric in x or y.
core::HeightMap pattern_map(int w, int h) {
  core::HeightMap m(w, h, w * 10e-9, h * 10e-9);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) m.at(c, r) = 1e-9 * (3.0 * c + 0.5 * r * r / h + 7.0 * std::sin(0.9 * c * r));
  return m;
}

}  // namespace

// 2-D view, gray map, one screen pixel per sample: each pixel shows
// round(255·ẑ) (Eq. 4.1) — within 1/255 for the 8-bit output's rounding.
TEST(Views2d, PixelsEqualNormalizedHeights) {
  const core::HeightMap m = pattern_map(64, 48);
  const core::Image img = test::render_2d(m, test::bare_2d(), 64, 48);
  const core::HeightMap zhat = core::normalized(m);
  int worst = 0;
  for (int r = 0; r < 48; ++r)
    for (int c = 0; c < 64; ++c) {
      const int expect = int(std::lround(255.0 * zhat.at(c, r)));
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(img.at(c, r)[k]) - expect));
    }
  EXPECT_LE(worst, 1);
  // Row 0 of the map is the top row of the picture: the pattern is not
  // symmetric, so a flip would show here.
  EXPECT_LT(img.at(0, 0)[0], img.at(63, 0)[0]);
}

// The same at 2x: every sample is a 2x2 block (nearest when magnified).
TEST(Views2d, MagnifiedSamplesAreSquares) {
  const core::HeightMap m = pattern_map(32, 24);
  const core::Image img = test::render_2d(m, test::bare_2d(), 64, 48);
  const core::HeightMap zhat = core::normalized(m);
  for (int r = 0; r < 48; ++r)
    for (int c = 0; c < 64; ++c)
      ASSERT_NEAR(img.at(c, r)[0], 255.0 * zhat.at(c / 2, r / 2), 1.0) << c << "," << r;
}

// A tilted plane levelled by the plane fit is flat: the 2-D view must be
// uniform (a renderer that stretched the rounding residue to [0,1] would
// show noise).
TEST(Views2d, LevelledTiltedPlaneIsUniform) {
  core::HeightMap m(80, 60, 8e-6, 6e-6);
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 80; ++c) m.at(c, r) = 3e-7 + 0.02 * m.x_of_col(c) - 0.035 * m.y_of_row(r);
  core::level_plane(m);
  const core::Image img = test::render_2d(m, test::bare_2d(), 80, 60);
  std::uint8_t lo = 255, hi = 0;
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 80; ++c) {
      lo = std::min(lo, img.at(c, r)[0]);
      hi = std::max(hi, img.at(c, r)[0]);
    }
  EXPECT_EQ(lo, hi);
  // The same plane before levelling spans the whole gray range.
  core::HeightMap tilted(80, 60, 8e-6, 6e-6);
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 80; ++c) tilted.at(c, r) = 0.02 * tilted.x_of_col(c) - 0.035 * tilted.y_of_row(r);
  const core::Image raw = test::render_2d(tilted, test::bare_2d(), 80, 60);
  EXPECT_GT(int(raw.at(79, 0)[0]) - int(raw.at(0, 59)[0]), 250);
}

namespace {

// Side view (orthographic, azimuth 0, elevation 0) of a step: left half at
// 0, right half at 100 nm. Returns the step's relief divided by the map's
// width, both in pixels, measured from the silhouette.
double step_relief_over_width(double z_range) {
  core::HeightMap m(128, 32, 4e-6, 1e-6);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 128; ++c) m.at(c, r) = c < 64 ? 0.0 : 100e-9;
  render::View3DSettings s = test::plain_3d();
  s.z_range = z_range;
  s.camera.azimuth_deg = 0;
  s.camera.elevation_deg = 0;
  s.camera.orthographic = true;
  const int W = 640, H = 480;
  const core::Image img = test::render_3d(m, s, W, H);
  // Top of the silhouette in a column; the map's left and right ends.
  const auto top = [&](int x) {
    for (int y = 0; y < H; ++y)
      if (!test::is_magenta(img.at(x, y))) return y;
    return H;
  };
  int left = W, right = -1;
  for (int x = 0; x < W; ++x)
    if (top(x) < H) {
      left = std::min(left, x);
      right = std::max(right, x);
    }
  const int width = right - left + 1;
  const int low = top(left + width / 4), high = top(left + 3 * width / 4);
  return double(low - high) / double(width);
}

}  // namespace

// Eq. 4.3: α_z = z_range/Δz, so doubling z_range (the --alpha-z factor)
// doubles the projected relief of a step relative to the lateral size.
// Tolerance 3 %: both reliefs are measured to ±1 px on ~60 and ~120 px.
TEST(Views3d, DoublingAlphaZDoublesStepRelief) {
  const double r1 = step_relief_over_width(0.5), r2 = step_relief_over_width(1.0);
  ASSERT_GT(r1, 0.02);
  EXPECT_NEAR(r2 / r1, 2.0, 0.06);
  // And Eq. 4.2-4.3 at the defaults: the map is 4 µm wide for xy_range 3, the
  // step (= Δz) is z_range 1 high, so relief/width = 1/3 · (4/(4·127/128)).
  EXPECT_NEAR(r2, (1.0 / 3.0) * 128.0 / 127.0, 0.012);
}

// The tip ball is drawn where the camera projects it: the pixel at the
// projection of its centre shows the tip's blue, and does not without a tip.
TEST(Views3d, TipSphereAtItsProjectedPixel) {
  core::HeightMap m(96, 96, 2e-6, 2e-6);
  for (int r = 0; r < 96; ++r)
    for (int c = 0; c < 96; ++c) m.at(c, r) = 20e-9 * std::sin(0.15 * c) * std::cos(0.1 * r);
  render::View3DSettings s = test::plain_3d();
  s.colormap = render::Colormap::gold;
  core::Scene scene;
  core::TipState tip;
  tip.apex_m = {0.6e-6, 1.3e-6, 30e-9};
  scene.tip = tip;
  const int W = 400, H = 300;
  for (const auto& [az, el] : {std::pair{30.0, 40.0}, std::pair{-120.0, 25.0}, std::pair{0.0, 90.0}}) {
    s.camera.azimuth_deg = az;
    s.camera.elevation_deg = el;
    const core::Image with = test::render_3d(m, s, W, H, scene);
    const core::Image without = test::render_3d(m, s, W, H);
    auto& r = *gl().renderer;
    const render::SceneScale sc = r.scene_scale(s);
    const double R = s.enlarged_tip_radius * s.xy_range / 3.0;
    const Eigen::Vector3d centre = sc.to_graphics(tip.apex_m) + Eigen::Vector3d(0, 0, R);
    Eigen::Vector3d px;
    ASSERT_TRUE(render::project_to_pixel(r.camera({0, 0, W, H}, s), centre, W, H, px));
    const int x = int(px.x()), y = int(px.y());
    ASSERT_TRUE(x >= 0 && x < W && y >= 0 && y < H) << az << "," << el;
    const std::uint8_t* p = with.at(x, y);
    EXPECT_GT(int(p[2]), int(p[0]) + 20) << "az " << az << " el " << el << ": not the tip's blue";
    const std::uint8_t* q = without.at(x, y);
    EXPECT_LT(int(q[2]), int(q[0])) << "az " << az << " el " << el << ": gold surface expected";
  }
}

// The level of detail leaves no cracks: looking straight down with a
// coarse error budget (so that coarse patches meet fine ones), every pixel
// inside the map's projected rectangle shows surface, never background.
TEST(Views3d, LevelOfDetailHasNoCracks) {
  core::HeightMap m(257, 257, 5e-6, 5e-6);
  for (int r = 0; r < 257; ++r)
    for (int c = 0; c < 257; ++c) {
      const double d = std::hypot(c - 90.0, r - 150.0);
      m.at(c, r) = (d < 40 ? 200e-9 * std::sqrt(1 - d * d / 1600) : 0.0) + 2e-9 * std::sin(0.7 * c) * std::sin(0.3 * r);
    }
  render::View3DSettings s = test::plain_3d();
  s.walls = false;
  s.camera.elevation_deg = 90;
  s.camera.azimuth_deg = 0;
  s.camera.orthographic = true;
  s.max_error_px = 6;
  render::TerrainDrawStats stats;
  const int W = 300, H = 300;
  const core::Image img = test::render_3d(m, s, W, H, {}, &stats);
  EXPECT_GT(stats.patches, 4);
  EXPECT_LT(stats.triangles, 256LL * 256 * 2 / 2) << "expected coarse patches somewhere";
  auto& r = *gl().renderer;
  const render::SceneScale sc = r.scene_scale(s);
  const render::CameraFrame f = r.camera({0, 0, W, H}, s);
  Eigen::Vector3d a, b;
  ASSERT_TRUE(render::project_to_pixel(f, {-sc.half_width, sc.half_depth, 0}, W, H, a));
  ASSERT_TRUE(render::project_to_pixel(f, {sc.half_width, -sc.half_depth, 0}, W, H, b));
  int holes = 0;
  for (int y = int(std::ceil(a.y())) + 1; y < int(b.y()) - 1; ++y)
    for (int x = int(std::ceil(a.x())) + 1; x < int(b.x()) - 1; ++x) holes += test::is_magenta(img.at(x, y));
  EXPECT_EQ(holes, 0);
}

// LOD against the naive full mesh on a small map: the same picture to
// within the requirement (< 1 % of pixels off by more than 8/255). Speed is
// measured by `telenano bench render`, not here.
TEST(Views3d, LevelOfDetailMatchesFullMesh) {
  core::HeightMap m(256, 256, 5e-6, 5e-6);
  for (int r = 0; r < 256; ++r)
    for (int c = 0; c < 256; ++c) {
      double z = 1e-9 * std::sin(1.3 * c + 0.7 * r);
      for (const auto& [x, y, rad] : {std::tuple{70.0, 80.0, 30.0}, std::tuple{170.0, 150.0, 45.0}}) {
        const double d2 = (c - x) * (c - x) + (r - y) * (r - y);
        if (d2 < rad * rad) z = std::max(z, 20e-9 * (rad + std::sqrt(rad * rad - d2)));
      }
      m.at(c, r) = z;
    }
  render::View3DSettings s;
  s.scale_bar = false;
  render::TerrainDrawStats lod_stats, naive_stats;
  const core::Image lod = test::render_3d(m, s, 640, 400, {}, &lod_stats);
  s.lod = false;
  const core::Image naive = test::render_3d(m, s, 640, 400, {}, &naive_stats);
  EXPECT_LT(lod_stats.triangles, naive_stats.triangles / 2);
  EXPECT_LT(core::fraction_differing(lod, naive, 8), 0.01);
}

// A map finer than the screen (1024² samples at 320x200: about four samples
// per pixel), where the LOD draws patches coarser than the map. The
// requirement's bound holds here too: measured 0.32 % of the pixels off by
// more than 8/255 (1.6 % with the earlier march on the averaged mip levels,
// whose streaks ran down the particles' walls), the rest on silhouettes.
// TELENANO_DUMP=PREFIX writes the two pictures and their difference.
TEST(Views3d, LevelOfDetailNearTheFullMeshOnAMapFinerThanTheScreen) {
  constexpr int n = 1024;
  core::HeightMap m(n, n, 20e-6, 20e-6);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      double z = 1e-9 * std::sin(0.31 * c + 0.17 * r);
      for (const auto& [x, y, rad] : {std::tuple{280.0, 320.0, 120.0}, std::tuple{680.0, 600.0, 180.0}}) {
        const double d2 = (c - x) * (c - x) + (r - y) * (r - y);
        if (d2 < rad * rad) z = std::max(z, 5e-9 * (rad + std::sqrt(rad * rad - d2)));
      }
      m.at(c, r) = z;
    }
  render::View3DSettings s;
  s.scale_bar = false;
  render::TerrainDrawStats lod_stats, naive_stats;
  const core::Image lod = test::render_3d(m, s, 320, 200, {}, &lod_stats);
  s.lod = false;
  const core::Image naive = test::render_3d(m, s, 320, 200, {}, &naive_stats);
  if (const char* dump = std::getenv("TELENANO_DUMP")) {
    edge::write_png(lod, std::string(dump) + "_lod.png");
    edge::write_png(naive, std::string(dump) + "_naive.png");
    core::Image diff(lod.width, lod.height, 3);
    for (int y = 0; y < lod.height; ++y)
      for (int x = 0; x < lod.width; ++x) {
        int d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(lod.at(x, y)[k]) - int(naive.at(x, y)[k])));
        diff.at(x, y)[0] = std::uint8_t(d > 8 ? 255 : 0);
        diff.at(x, y)[1] = std::uint8_t(std::min(255, d * 8));
      }
    edge::write_png(diff, std::string(dump) + "_diff.png");
  }
  EXPECT_LT(lod_stats.triangles, naive_stats.triangles / 20);
  EXPECT_LT(core::fraction_differing(lod, naive, 8), 0.01);
}
