// Pure functions of the views: SI labels, scale bars, colour maps, the
// Eq. 4.1-4.3 scaling and the composite layout. No GL.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/si_format.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/layout.hpp"
#include "render/mipmap.hpp"
#include "render/scene_scale.hpp"

using namespace telenano;

TEST(Units, SiPrefixesFollowTheValue) {
  EXPECT_EQ(core::format_si(250e-9, "m"), "250 nm");
  EXPECT_EQ(core::format_si(1.5e-6, "m"), "1.5 µm");
  EXPECT_EQ(core::format_si(999.96e-9, "m"), "1 µm");  // rounds up into the next prefix
  EXPECT_EQ(core::format_si(-3e-12, "V"), "-3 pV");
  EXPECT_EQ(core::format_si(0, "m"), "0 m");
  EXPECT_EQ(core::format_si_like(0, 2e-6, "m"), "0 µm");
  EXPECT_EQ(core::format_si_like(500e-9, 2e-6, "m"), "0.5 µm");
}

TEST(Units, ScaleBarIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(core::choose_scale_bar(3.7e-6).length_m, 2e-6);
  EXPECT_EQ(core::choose_scale_bar(3.7e-6).label, "2 µm");
  EXPECT_DOUBLE_EQ(core::choose_scale_bar(9.99e-7).length_m, 5e-7);
  EXPECT_EQ(core::choose_scale_bar(9.99e-7).label, "500 nm");
  EXPECT_DOUBLE_EQ(core::choose_scale_bar(1e-5).length_m, 1e-5);
  EXPECT_EQ(core::choose_scale_bar(1.2e-9).label, "1 nm");
  EXPECT_EQ(core::choose_scale_bar(0).length_m, 0);
}

TEST(Colormaps, GrayIsTheIdentityAndNamesParse) {
  const auto& g = render::colormap_table(render::Colormap::gray);
  for (int i = 0; i < 256; ++i) EXPECT_EQ(g[std::size_t(i)][1], i);
  EXPECT_EQ(render::parse_colormap("gold"), render::Colormap::gold);
  EXPECT_THROW(render::parse_colormap("jet"), InputError);
}

namespace {
// CIE L* of an sRGB colour.
double lightness(const render::Rgb8& c) {
  const auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const double Y = 0.2126 * lin(c[0] / 255.0) + 0.7152 * lin(c[1] / 255.0) + 0.0722 * lin(c[2] / 255.0);
  return Y > 0.008856 ? 116 * std::cbrt(Y) - 16 : 903.3 * Y;
}
}  // namespace

namespace {
std::array<double, 3> lab(const render::Rgb8& c) {
  const auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const double r = lin(c[0] / 255.0), g = lin(c[1] / 255.0), b = lin(c[2] / 255.0);
  const double X = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047, Y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               Z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116; };
  return {116 * f(Y) - 16, 500 * (f(X) - f(Y)), 200 * (f(Y) - f(Z))};
}
}  // namespace

// The perceptually uniform map: lightness rises linearly (16 -> 92 by
// design), and the colour difference between entries 16 apart stays within
// a factor 2.5 along the map. Tolerances: 8-bit rounding moves L* by up to
// ~0.6 per entry.
TEST(Colormaps, UniformMapHasEvenSteps) {
  const auto& u = render::colormap_table(render::Colormap::uniform);
  EXPECT_NEAR(lightness(u[0]), 16, 1);
  EXPECT_NEAR(lightness(u[255]), 92, 1);
  double lo = 1e9, hi = 0;
  for (int i = 16; i < 256; i += 16) {
    EXPECT_NEAR(lightness(u[std::size_t(i)]) - lightness(u[std::size_t(i - 16)]), 76.0 * 16 / 255, 0.8) << i;
    const auto a = lab(u[std::size_t(i - 16)]), b = lab(u[std::size_t(i)]);
    const double de = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    lo = std::min(lo, de);
    hi = std::max(hi, de);
  }
  EXPECT_LT(hi / lo, 2.5);
  // Dark violet to yellow, like viridis: blue dominates at the start, red+green at the end.
  EXPECT_GT(u[0][2], u[0][1]);
  EXPECT_GT(u[255][0] + u[255][1], 3 * u[255][2]);
}

TEST(Colormaps, GoldRisesFromDarkToPale) {
  const auto& g = render::colormap_table(render::Colormap::gold);
  for (int i = 8; i < 256; i += 8) EXPECT_GT(lightness(g[std::size_t(i)]), lightness(g[std::size_t(i - 8)]));
  EXPECT_GT(g[128][0], g[128][2] + 100);  // warm
}

// Eq. 4.2-4.3 on a 10 x 5 µm map with 200 nm of relief.
TEST(SceneScale, AlphasFollowEquations42And43) {
  core::HeightMap m(100, 50, 10e-6, 5e-6);
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c < 100; ++c) m.at(c, r) = -50e-9 + 200e-9 * c / 99.0;
  const auto range = render::height_range(m);
  EXPECT_FALSE(range.flat);
  const auto s = render::make_scene_scale(m, range, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(s.alpha_xy, 3.0 / 10e-6);
  EXPECT_NEAR(s.alpha_z, 1.0 / 200e-9, 1e-6 / 200e-9);
  // Sample corners and heights land where Eq. 4.1 puts them.
  const Eigen::Vector3d top_left = s.to_graphics(m.x_of_col(0), m.y_of_row(0), m.at(0, 0));
  EXPECT_NEAR(top_left.x(), -s.half_width, 1e-12);
  EXPECT_NEAR(top_left.y(), s.half_depth, 1e-12);
  EXPECT_NEAR(top_left.z(), 0.0, 1e-12);
  EXPECT_NEAR(s.to_graphics(m.x_of_col(99), 0, m.at(99, 0)).z(), 1.0, 1e-9);
  const Eigen::Vector3d back = s.to_sample(s.to_graphics(1e-6, 2e-6, 3e-8));
  EXPECT_NEAR(back.x(), 1e-6, 1e-18);
  EXPECT_NEAR(back.y(), 2e-6, 1e-18);
  EXPECT_NEAR(back.z(), 3e-8, 1e-20);
  // Heights normalized to [0, 1].
  const auto zhat = render::normalized_heights(m, range);
  EXPECT_FLOAT_EQ(zhat[0], 0.f);
  EXPECT_FLOAT_EQ(zhat[99], 1.f);
}

TEST(SceneScale, LevellingResidueCountsAsFlat) {
  core::HeightMap m(40, 30, 4e-6, 3e-6);
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 40; ++c) m.at(c, r) = 1e-7 + 0.01 * m.x_of_col(c) + 0.02 * m.y_of_row(r);
  core::level_plane(m);
  EXPECT_TRUE(render::height_range(m).flat);
  m.at(3, 3) += 1e-12;  // a picometre is real relief
  EXPECT_FALSE(render::height_range(m).flat);
}

TEST(Layout, CompositePanelsTileTheTarget) {
  const auto l = render::composite_layout(1280, 800);
  EXPECT_EQ(l.view3d.x, 0);
  EXPECT_EQ(l.view3d.height, 800);
  EXPECT_GT(l.view3d.width, l.view2d.width);
  EXPECT_EQ(l.view2d.x, l.om.x);
  EXPECT_EQ(l.view2d.x + l.view2d.width, 1280);
  EXPECT_EQ(l.om.y + l.om.height, 800);
  EXPECT_LT(l.view3d.x + l.view3d.width, l.view2d.x);  // a gutter
  EXPECT_LT(l.view2d.y + l.view2d.height, l.om.y);
}

// The orbit camera's controls: rotate (elevation clamped), zoom (distance
// divided), pan (target moves in the view plane by the dragged pixels),
// reset; and the light-from-the-eye frame: the eye looks at the target.
TEST(Camera, OrbitControls) {
  const std::vector<Eigen::Vector3d> box = {{-1.5, -1.5, 0}, {1.5, 1.5, 1}, {-1.5, 1.5, 0}, {1.5, -1.5, 1}};
  const Eigen::Vector3d centre(0, 0, 0.5);
  render::OrbitCamera cam;
  const auto f0 = render::camera_frame(cam, centre, box, 800, 600);
  const double d0 = (f0.eye - f0.target).norm();
  cam.zoom_by(2.0);
  const auto f1 = render::camera_frame(cam, centre, box, 800, 600);
  EXPECT_NEAR((f1.eye - f1.target).norm(), d0 / 2, 1e-9);
  cam.rotate(0, 100);
  EXPECT_DOUBLE_EQ(cam.elevation_deg, 90.0);
  cam.rotate(400, -500);
  EXPECT_DOUBLE_EQ(cam.elevation_deg, -89.0);
  EXPECT_NEAR(cam.azimuth_deg, 70.0, 1e-9);  // 30 + 400 wrapped
  cam.reset();
  EXPECT_DOUBLE_EQ(cam.zoom, 1.0);
  // Panning by 100 px moves the target 100 px across the screen: the old
  // target now projects 100 px to the right of the centre.
  const auto before = render::camera_frame(cam, centre, box, 800, 600);
  cam.pan_pixels(100, 0, before);
  const auto after = render::camera_frame(cam, centre, box, 800, 600);
  Eigen::Vector3d p;
  ASSERT_TRUE(render::project_to_pixel(after, before.target, 800, 600, p));
  EXPECT_NEAR(p.x() - 400, 100, 1.0);
  EXPECT_NEAR(p.y() - 300, 0, 1.0);
  // Elevation 90 looks straight down with the map's far edge (+y) up.
  cam.reset();
  cam.elevation_deg = 90;
  cam.azimuth_deg = 0;
  const auto top = render::camera_frame(cam, centre, box, 800, 600);
  Eigen::Vector3d far_edge, near_edge;
  ASSERT_TRUE(render::project_to_pixel(top, {0, 1.5, 0}, 800, 600, far_edge));
  ASSERT_TRUE(render::project_to_pixel(top, {0, -1.5, 0}, 800, 600, near_edge));
  EXPECT_LT(far_edge.y(), near_edge.y());
}

// The ray march's maximum pyramid (render/mipmap.hpp) on a map of odd,
// unequal sides: level 0 is the cells, each level halves the one below with
// floor (GL's mip chain), and every texel of level L is exactly the largest
// corner height of the cells it covers, [i·2^L, (i+1)·2^L) per axis, the
// last texel of a row or column reaching the edge. Exact comparison: the
// pyramid only takes maxima of the given floats.
TEST(MaxPyramid, EachTexelIsTheLargestHeightOfTheCellsItCovers) {
  const int xres = 38, yres = 24;  // 37 x 23 cells: odd sizes at several levels
  std::vector<float> h(std::size_t(xres) * yres);
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = float((i * 7919) % 1009) / 1009.f;
  const auto z = [&](int c, int r) { return h[std::size_t(r) * xres + std::size_t(c)]; };
  const std::vector<std::vector<float>> levels = render::max_pyramid(h, xres, yres);
  int w = xres - 1, hh = yres - 1;
  ASSERT_EQ(levels.size(), 6u);  // 37x23, 18x11, 9x5, 4x2, 2x1, 1x1
  for (std::size_t L = 0; L < levels.size(); ++L) {
    ASSERT_EQ(levels[L].size(), std::size_t(w) * std::size_t(hh)) << "level " << L;
    for (int j = 0; j < hh; ++j)
      for (int i = 0; i < w; ++i) {
        const int c0 = i << L, r0 = j << L;
        const int c1 = i == w - 1 ? xres - 1 : (i + 1) << L, r1 = j == hh - 1 ? yres - 1 : (j + 1) << L;
        float expected = 0.f;
        for (int r = r0; r <= r1; ++r)
          for (int c = c0; c <= c1; ++c) expected = std::max(expected, z(c, r));
        EXPECT_EQ(levels[L][std::size_t(j) * std::size_t(w) + std::size_t(i)], expected) << "level " << L << " " << i << "," << j;
      }
    w = std::max(w / 2, 1), hh = std::max(hh / 2, 1);
  }
}
