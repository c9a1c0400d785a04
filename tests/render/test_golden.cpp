// Golden images: small renders of fixed scenes compared with the PNGs in
// tests/render/golden/. Regenerate after an intended change with
//   TELENANO_UPDATE_GOLDEN=1 ./build/bin/test_render --gtest_filter='Golden*'
// and look at every picture before committing it.
//
// Tolerance, and why: llvmpipe is deterministic for one Mesa/LLVM build, but
// another Mesa release or a CPU with a different vector width can round
// interpolated attributes differently, which moves some edge pixels by one
// and changes smooth shading by a few levels. So at most 0.5 % of the
// pixels may differ by more than 24/255, and the mean difference must stay
// under 1.5/255. A real regression (a colour map, a transform, a missing
// object or label) changes far more than that.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/edge/png_file.hpp"
#include "app/vision/om_synthetic.hpp"
#include "render/layout.hpp"
#include "render_fixture.hpp"

using namespace telenano;

namespace {

// Two latex-like spheres on a gently rippled substrate, 4 x 3 µm.
core::HeightMap golden_map() {
  core::HeightMap m(160, 120, 4e-6, 3e-6);
  for (int r = 0; r < m.yres; ++r)
    for (int c = 0; c < m.xres; ++c) {
      const double x = m.x_of_col(c), y = m.y_of_row(r);
      double z = 4e-9 * std::sin(x * 4e6) * std::cos(y * 3e6);
      for (const auto& [px, py, pr] : {std::tuple{1.2e-6, 1.1e-6, 0.35e-6}, std::tuple{2.8e-6, 1.9e-6, 0.5e-6}}) {
        const double d2 = (x - px) * (x - px) + (y - py) * (y - py);
        if (d2 < pr * pr) z = std::max(z, pr + std::sqrt(pr * pr - d2));
      }
      m.at(c, r) = z;
    }
  return m;
}

// The substrate alone: particles are then drawn as spheres (the pushing
// simulation's case, where they move over the scanned substrate).
core::HeightMap golden_substrate() {
  core::HeightMap m(160, 120, 4e-6, 3e-6);
  for (int r = 0; r < m.yres; ++r)
    for (int c = 0; c < m.xres; ++c) m.at(c, r) = 4e-9 * std::sin(m.x_of_col(c) * 4e6) * std::cos(m.y_of_row(r) * 3e6);
  return m;
}

core::Scene golden_scene() {
  core::Scene s;
  core::TipState tip;
  tip.apex_m = {2.0e-6, 0.8e-6, 4e-9};
  s.tip = tip;
  s.trail_duration_s = 1.0;
  for (int i = 0; i < 20; ++i)
    s.trail.push_back({{0.6e-6 + 0.07e-6 * i, 0.8e-6 + 0.25e-6 * std::sin(0.4 * i), 4e-9}, 1.0 - i / 20.0});
  s.particles.push_back({{1.2e-6, 1.1e-6, 0.35e-6}, 0.35e-6, 0, false, false});
  s.particles.push_back({{2.8e-6, 1.9e-6, 0.5e-6}, 0.5e-6, 1, true, false});
  return s;
}

void check_golden(const core::Image& actual, const std::string& name) {
  const std::string path = std::string(TELENANO_SOURCE_DIR) + "/tests/render/golden/" + name;
  if (const char* u = std::getenv("TELENANO_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    edge::write_png(actual, path);
    GTEST_SKIP() << "wrote " << path << " (look at it before committing)";
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing (TELENANO_UPDATE_GOLDEN=1 makes it)";
  const core::Image golden = edge::read_png(path);
  ASSERT_EQ(golden.width, actual.width);
  ASSERT_EQ(golden.height, actual.height);
  double sum = 0;
  for (std::size_t i = 0; i < golden.pixels.size(); i += 4)
    for (std::size_t k = 0; k < 3; ++k) sum += std::abs(int(golden.pixels[i + k]) - int(actual.pixels[i + k]));
  const double mean = sum / (3.0 * golden.width * golden.height);
  const double off = core::fraction_differing(golden, actual, 24);
  if (off > 0.005 || mean > 1.5) edge::write_png(actual, name + ".actual.png");  // in the build folder, to look at
  EXPECT_LE(off, 0.005) << name << ": see " << name << ".actual.png";
  EXPECT_LE(mean, 1.5) << name;
}

}  // namespace

TEST(Golden, View3d) {
  render::View3DSettings s;
  s.axes = true;
  s.show_particles = false;  // the map holds them already
  const core::Image img = test::render_3d(golden_map(), s, 320, 240, golden_scene());
  check_golden(img, "view3d.png");
}

TEST(Golden, View3dParticleSpheresUniform) {
  render::View3DSettings s;
  s.colormap = render::Colormap::uniform;
  s.camera.azimuth_deg = -35;
  s.camera.elevation_deg = 55;
  s.tip_scale = render::TipScale::true_scale;
  const core::Image img = test::render_3d(golden_substrate(), s, 320, 240, golden_scene());
  check_golden(img, "view3d_spheres_uniform.png");
}

TEST(Golden, View2dOverlays) {
  render::View2DSettings s;
  s.profile_m = std::array<Eigen::Vector2d, 2>{Eigen::Vector2d(0.4e-6, 2.6e-6), Eigen::Vector2d(3.6e-6, 0.5e-6)};
  s.traces_m.push_back({{0.5e-6, 0.4e-6}, {1.0e-6, 0.6e-6}, {1.5e-6, 0.45e-6}, {2.0e-6, 0.7e-6}});
  const core::Image img = test::render_2d(golden_map(), s, 320, 240, golden_scene());
  check_golden(img, "view2d.png");
}

TEST(Golden, Composite) {
  auto& r = *test::gl().renderer;
  const core::HeightMap map = golden_map();
  const core::Scene scene = golden_scene();
  r.set_height_map(map);
  vision::OmOptions om;
  om.tip_m = scene.tip->apex_m.head<2>();
  r.set_om_frame(vision::synthesize_om_image(map, scene.particles, om), core::PixelOrder::rgb);
  render::Framebuffer fb(480, 300, 0);
  fb.bind();
  render::View3DSettings v3;
  v3.show_particles = false;
  render::draw_composite(r, 480, 300, v3, render::View2DSettings{}, scene);
  check_golden(fb.read_rgba(), "composite.png");
}
