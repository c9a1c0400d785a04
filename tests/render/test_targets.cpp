// The texture target the desktop app's views draw into, and the orbit
// camera's frame for input it must not trust (issue 13: a script's NaN or
// huge camera values put NaN pixels in the app's labels).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "render/camera.hpp"
#include "render/gl.hpp"
#include "render/texture_target.hpp"
#include "tests/render/render_fixture.hpp"

using namespace telenano;

namespace {

// The bound framebuffer's pixels (RGBA) after a clear to `rgb`.
std::vector<unsigned char> clear_and_read(int w, int h, float r, float g, float b) {
  glClearColor(r, g, b, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  std::vector<unsigned char> px(std::size_t(w) * std::size_t(h) * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  return px;
}

int count_rgb(const std::vector<unsigned char>& px, int r, int g, int b) {
  int n = 0;
  for (std::size_t i = 0; i + 3 < px.size(); i += 4) n += px[i] == r && px[i + 1] == g && px[i + 2] == b;
  return n;
}

}  // namespace

TEST(TextureTarget, HoldsWhatIsDrawnAndFollowsItsSize) {
  test::gl();  // a current context
  GLint before = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &before);
  {
    render::TextureTarget t;
    t.bind(32, 16);
    ASSERT_EQ(t.width(), 32);
    ASSERT_EQ(t.height(), 16);
    ASSERT_NE(t.texture(), 0u);
    // Every pixel of the bound target takes the clear (exact: 0 and 255 are exact in RGBA8).
    EXPECT_EQ(count_rgb(clear_and_read(32, 16, 1, 0, 0), 255, 0, 0), 32 * 16);
    // The same size keeps the texture; another size makes a new one of that size.
    const unsigned texture = t.texture();
    t.bind(32, 16);
    EXPECT_EQ(t.texture(), texture);
    t.bind(64, 8);
    EXPECT_EQ(t.width(), 64);
    EXPECT_EQ(t.height(), 8);
    GLint viewport[4] = {};
    glGetIntegerv(GL_VIEWPORT, viewport);
    EXPECT_EQ(viewport[2], 64);
    EXPECT_EQ(viewport[3], 8);
    EXPECT_EQ(count_rgb(clear_and_read(64, 8, 0, 1, 0), 0, 255, 0), 64 * 8);
    // A degenerate size is one pixel, not a GL error.
    t.bind(0, -3);
    EXPECT_EQ(t.width(), 1);
    EXPECT_EQ(t.height(), 1);
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(before));
}

TEST(OrbitCamera, NonFiniteAndHugeValuesStillGiveAFiniteFrame) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // The content of a 3 x 3 x 1 block, as the renderer passes it.
  std::vector<Eigen::Vector3d> content;
  for (double x : {-1.5, 1.5})
    for (double y : {-1.5, 1.5})
      for (double z : {0.0, 1.0}) content.emplace_back(x, y, z);
  struct Case {
    const char* what;
    double azimuth, elevation, zoom;
  };
  // The lines of issue 13's scripts, and more of their kind.
  for (const Case& c : {Case{"camera nan 40 1", nan, 40, 1}, Case{"camera 30 40 0", 30, 40, 0},
                        Case{"camera 1e308 -1e308 1", 1e308, -1e308, 1}, Case{"camera inf nan inf", inf, nan, inf},
                        Case{"camera 30 90 -2", 30, 90, -2}}) {
    SCOPED_TRACE(c.what);
    render::OrbitCamera cam;
    cam.azimuth_deg = c.azimuth, cam.elevation_deg = c.elevation, cam.zoom = c.zoom;
    const render::OrbitCamera b = cam.bounded();
    EXPECT_TRUE(std::isfinite(b.azimuth_deg) && std::isfinite(b.elevation_deg) && std::isfinite(b.zoom));
    EXPECT_GE(b.elevation_deg, render::OrbitCamera::kMinElevationDeg);
    EXPECT_LE(b.elevation_deg, render::OrbitCamera::kMaxElevationDeg);
    EXPECT_GE(b.zoom, render::OrbitCamera::kMinZoom);
    EXPECT_LE(b.zoom, render::OrbitCamera::kMaxZoom);
    const render::CameraFrame f = render::camera_frame(cam, {0, 0, 0.5}, content, 640, 480);
    EXPECT_TRUE(f.view.allFinite());
    EXPECT_TRUE(f.projection.allFinite());
    EXPECT_TRUE(f.eye.allFinite());
    // The block's centre projects to a finite pixel.
    Eigen::Vector3d px;
    if (render::project_to_pixel(f, {0, 0, 0.5}, 640, 480, px)) {
      EXPECT_TRUE(px.allFinite());
    }
  }
  // In range, bounded() changes nothing (the command line's pictures stay as they were).
  render::OrbitCamera in_range;
  in_range.azimuth_deg = -200, in_range.elevation_deg = 89.5, in_range.zoom = 3;
  const render::OrbitCamera same = in_range.bounded();
  EXPECT_EQ(same.azimuth_deg, -200);
  EXPECT_EQ(same.elevation_deg, 89.5);
  EXPECT_EQ(same.zoom, 3);
  // A NaN point has no pixel.
  const render::CameraFrame f = render::camera_frame(render::OrbitCamera{}, {0, 0, 0.5}, content, 640, 480);
  Eigen::Vector3d px;
  EXPECT_FALSE(render::project_to_pixel(f, {nan, 0, 0}, 640, 480, px));
}
