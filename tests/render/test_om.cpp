// The synthetic optical-microscope image (Sec. 3.2.1, Table 3.1, Fig. 3.6)
// and the OM panel.
#include <gtest/gtest.h>

#include <cmath>

#include "app/vision/om_synthetic.hpp"
#include "render_fixture.hpp"

using namespace telenano;

namespace {
double mean_rgb(const core::Image& img, int x, int y, int k, int radius = 1) {
  double s = 0;
  int n = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx, ++n) s += img.at(x + dx, y + dy)[k];
  return s / n;
}
}  // namespace

// 640x480 at 95 nm/pixel; a 2 µm gold particle 6 µm right of the field centre
// shows as a warm spot 63 pixels right of the middle; the tip, under the
// cantilever, is hidden in its dark silhouette; bare Si is a light grey.
TEST(OmImage, ScaleParticleAndHiddenTip) {
  core::HeightMap flat(64, 64, 20e-6, 20e-6);  // centre (10, 10) µm
  std::vector<core::ParticleState> particles = {{{16e-6, 10e-6, 1e-6}, 1e-6, 0, false}};
  vision::OmOptions o;
  o.tip_m = Eigen::Vector2d(10e-6, 4e-6);  // beam from the top down to 5 µm past this
  o.noise = 0;
  const core::Image img = vision::synthesize_om_image(flat, particles, o);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  ASSERT_EQ(img.channels, 3);
  const int px = 320 + int(std::lround(6e-6 / 95e-9)), py = 240;
  // The particle's top reflects gold: red clearly above blue.
  EXPECT_GT(mean_rgb(img, px, py, 0) - mean_rgb(img, px, py, 2), 40);
  // Bare Si 10 µm below the centre: grey, bright.
  const int sx = 320, sy = 240 + int(10e-6 / 95e-9);
  EXPECT_GT(mean_rgb(img, sx, sy, 1, 2), 150);
  EXPECT_LT(std::abs(mean_rgb(img, sx, sy, 0, 2) - mean_rgb(img, sx, sy, 2, 2)), 25);
  // The tip (6 µm above the centre) lies under the dark beam.
  const int tx = 320, ty = 240 - int(std::lround(6e-6 / 95e-9));
  EXPECT_LT(mean_rgb(img, tx, ty, 1, 2), 0.5 * mean_rgb(img, sx, sy, 1, 2));
  // Diffraction blur: no sharp edge at the particle's rim (radius 10.5 px):
  // neighbouring pixels across it differ by far less than the full contrast.
  const int rim = px + 10;
  EXPECT_LT(std::abs(mean_rgb(img, rim, py, 1, 0) - mean_rgb(img, rim + 1, py, 1, 0)), 40);
}

TEST(OmImage, SeededNoiseIsReproducible) {
  core::HeightMap flat(16, 16, 5e-6, 5e-6);
  vision::OmOptions o;
  o.width = 64;
  o.height = 48;
  const auto a = vision::synthesize_om_image(flat, {}, o), b = vision::synthesize_om_image(flat, {}, o);
  EXPECT_EQ(a.pixels, b.pixels);
  o.seed = 2;
  EXPECT_NE(a.pixels, vision::synthesize_om_image(flat, {}, o).pixels);
}

// The OM panel shows a BGR frame at its aspect ratio, letterboxed.
TEST(OmPanel, FrameAtItsAspectRatio) {
  core::Image frame(40, 20, 3);  // 2:1, BGR: pure blue in the left half, red in the right
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      std::uint8_t* p = frame.at(x, y);
      p[0] = x < 20 ? 255 : 0;
      p[1] = 0;
      p[2] = x < 20 ? 0 : 255;
    }
  auto& r = *test::gl().renderer;
  r.set_om_frame(frame, core::PixelOrder::bgr);
  render::Framebuffer fb(200, 200, 0);
  fb.bind();
  r.begin_frame(200, 200);
  r.draw_om({0, 0, 200, 200});
  const core::Image img = fb.read_rgba();
  // 200 x 100 picture centred: black bars above and below.
  EXPECT_EQ(img.at(100, 20)[0] + img.at(100, 20)[1] + img.at(100, 20)[2], 0);
  EXPECT_EQ(img.at(100, 180)[2], 0);
  EXPECT_GT(img.at(40, 100)[2], 200);  // left half: blue (from BGR)
  EXPECT_LT(img.at(40, 100)[0], 50);
  EXPECT_GT(img.at(160, 100)[0], 200);  // right half: red
  EXPECT_NEAR(r.om_aspect(), 2.0, 1e-12);
}
