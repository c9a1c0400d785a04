// Picking in the 3-D view (render/pick.hpp): the ray through a pixel meets
// the drawn height surface where it should. Each test knows the answer from
// the geometry: a plane's height, a ridge in front of the ground, the
// background, and the projection the renderer draws with.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.hpp"
#include "render/pick.hpp"
#include "render/scene_scale.hpp"
#include "render_fixture.hpp"

using namespace telenano;
using test::gl;

namespace {

// A camera framing the map's block, as the renderer frames it (corners at
// the lowest and highest surface point), without a GL context.
render::CameraFrame frame_for(const render::SceneScale& sc, const render::OrbitCamera& cam, int w, int h) {
  std::vector<Eigen::Vector3d> content;
  for (double x : {-sc.half_width, sc.half_width})
    for (double y : {-sc.half_depth, sc.half_depth})
      for (double z : {0.0, sc.z_range}) content.emplace_back(x, y, z);
  return render::camera_frame(cam, {0, 0, 0.5 * sc.z_range}, content, w, h);
}

}  // namespace

// A flat plane at 5 nm: every pixel over the map hits it at exactly that
// height, at the point that projects back onto the pixel (float projection:
// 1e-3 px).
TEST(Pick3d, FlatPlaneAtKnownHeight) {
  core::HeightMap m(50, 40, 5e-6, 4e-6);
  for (double& z : m.data) z = 5e-9;
  const render::SceneScale sc = render::make_scene_scale(m, render::height_range(m), 3.0, 1.0);
  const render::PickSurface surface(m);
  const int W = 320, H = 240;
  render::OrbitCamera cam;
  const render::CameraFrame f = frame_for(sc, cam, W, H);
  int hits = 0;
  for (const Eigen::Vector2d& px : {Eigen::Vector2d(160, 120), Eigen::Vector2d(120.5, 140.25), Eigen::Vector2d(200, 100)}) {
    const auto hit = render::pick_3d(surface, sc, f, W, H, px);
    ASSERT_TRUE(hit) << px.transpose();
    ++hits;
    EXPECT_NEAR(hit->position_m.z(), 5e-9, 1e-20);
    EXPECT_FALSE(hit->on_wall);
    Eigen::Vector3d back;
    ASSERT_TRUE(render::project_to_pixel(f, hit->graphics, W, H, back));
    EXPECT_NEAR(back.x(), px.x(), 1e-3);
    EXPECT_NEAR(back.y(), px.y(), 1e-3);
    // Sample coordinates and metres agree (sample centres at (c + 0.5)·dx).
    EXPECT_NEAR(hit->position_m.x(), m.x_of_col(hit->sample.x()), 1e-15);
    EXPECT_NEAR(hit->position_m.y(), m.y_of_row(hit->sample.y()), 1e-15);
  }
  EXPECT_EQ(hits, 3);
}

// A ridge across the map (rows 40-50 at 100 nm, the rest at 0) seen from the
// front (azimuth 0: large rows are near the eye) at a low elevation: the
// pixel where the far ground at row 25 projects is covered by the ridge's
// near face, so the pick lands on that face (rows 50-51, between the heights),
// not on the ground behind it.
TEST(Pick3d, StepNearFaceOccludesTheFarGround) {
  core::HeightMap m(64, 64, 6.4e-6, 6.4e-6);
  for (int r = 40; r <= 50; ++r)
    for (int c = 0; c < 64; ++c) m.at(c, r) = 100e-9;
  const render::SceneScale sc = render::make_scene_scale(m, render::height_range(m), 3.0, 1.0);
  const render::PickSurface surface(m);
  const int W = 400, H = 300;
  render::OrbitCamera cam;
  cam.azimuth_deg = 0;
  cam.elevation_deg = 20;
  const render::CameraFrame f = frame_for(sc, cam, W, H);
  const Eigen::Vector3d ground = render::surface_point(surface, sc, 32, 25);
  Eigen::Vector3d px;
  ASSERT_TRUE(render::project_to_pixel(f, ground, W, H, px));
  const auto hit = render::pick_3d(surface, sc, f, W, H, px.head<2>());
  ASSERT_TRUE(hit);
  EXPECT_GT(hit->sample.y(), 50.0);
  EXPECT_LT(hit->sample.y(), 51.0);
  EXPECT_GT(hit->position_m.z(), 0.0);
  EXPECT_LT(hit->position_m.z(), 100e-9);
  EXPECT_NEAR(hit->sample.x(), 32.0, 1.0);
  // The same pixel seen from above (no occlusion) finds the ground point.
  cam.elevation_deg = 90;
  const render::CameraFrame top = frame_for(sc, cam, W, H);
  ASSERT_TRUE(render::project_to_pixel(top, ground, W, H, px));
  const auto down = render::pick_3d(surface, sc, top, W, H, px.head<2>());
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->sample.x(), 32.0, 1e-3);
  EXPECT_NEAR(down->sample.y(), 25.0, 1e-3);
  EXPECT_NEAR(down->position_m.z(), 0.0, 1e-18);
}

// The map zoomed out to the middle of the view: a corner pixel's ray passes
// beside it (no hit), and a ray looking above the horizon too.
TEST(Pick3d, RayBesideTheMapMisses) {
  core::HeightMap m(32, 32, 1e-6, 1e-6);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) m.at(c, r) = 1e-9 * c;
  const render::SceneScale sc = render::make_scene_scale(m, render::height_range(m), 3.0, 1.0);
  const render::PickSurface surface(m);
  const int W = 320, H = 240;
  render::OrbitCamera cam;
  cam.zoom = 0.3;
  const render::CameraFrame f = frame_for(sc, cam, W, H);
  EXPECT_FALSE(render::pick_3d(surface, sc, f, W, H, {2, 2}));
  EXPECT_FALSE(render::pick_3d(surface, sc, f, W, H, {W - 2.0, H - 2.0}));
  EXPECT_TRUE(render::pick_3d(surface, sc, f, W, H, {W / 2.0, H / 2.0})) << "the centre shows the map";
  cam.zoom = 1;
  cam.elevation_deg = 3;
  const render::CameraFrame low = frame_for(sc, cam, W, H);
  EXPECT_FALSE(render::pick_3d(surface, sc, low, W, H, {W / 2.0, 1.0})) << "above the horizon";
}

// Consistency with the projection the renderer draws with (the one
// Views3d.TipSphereAtItsProjectedPixel checks against the picture): a
// surface point projected to a pixel and picked back comes back within half
// a sample. Points that no other part of the surface can hide: the highest
// sample from every side, and a grid of points seen from above.
TEST(Pick3d, AgreesWithTheRenderersProjection) {
  core::HeightMap m(96, 96, 2e-6, 2e-6);
  for (int r = 0; r < 96; ++r)
    for (int c = 0; c < 96; ++c) m.at(c, r) = 20e-9 * std::sin(0.15 * c) * std::cos(0.1 * r);
  render::View3DSettings s = test::plain_3d();
  auto& r = *gl().renderer;
  r.set_height_map(m);
  const render::PickSurface surface(m);
  const render::SceneScale sc = r.scene_scale(s);
  int top_c = 0, top_r = 0;
  for (int rr = 0; rr < 96; ++rr)
    for (int c = 0; c < 96; ++c)
      if (m.at(c, rr) > m.at(top_c, top_r)) top_c = c, top_r = rr;
  const int W = 400, H = 300;
  const auto check = [&](const render::CameraFrame& f, double col, double row) {
    Eigen::Vector3d px;
    ASSERT_TRUE(render::project_to_pixel(f, render::surface_point(surface, sc, col, row), W, H, px));
    const auto hit = render::pick_3d(surface, sc, f, W, H, px.head<2>());
    ASSERT_TRUE(hit) << col << "," << row;
    EXPECT_LT((hit->sample - Eigen::Vector2d(col, row)).norm(), 0.5) << col << "," << row;
    EXPECT_NEAR(hit->position_m.x(), m.x_of_col(col), 0.5 * m.dx_m());
    EXPECT_NEAR(hit->position_m.y(), m.y_of_row(row), 0.5 * m.dy_m());
  };
  for (const auto& [az, el] : {std::pair{30.0, 40.0}, std::pair{-120.0, 25.0}, std::pair{0.0, 90.0}}) {
    SCOPED_TRACE(testing::Message() << "az " << az << " el " << el);
    s.camera.azimuth_deg = az;
    s.camera.elevation_deg = el;
    check(r.camera({0, 0, W, H}, s), top_c, top_r);
  }
  s.camera.azimuth_deg = 0;
  s.camera.elevation_deg = 90;
  const render::CameraFrame top = r.camera({0, 0, W, H}, s);
  for (double row = 5; row < 95; row += 17.3)
    for (double col = 3; col < 95; col += 19.1) check(top, col, row);
}
