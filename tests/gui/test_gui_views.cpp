// The app's views (app/gui/views.hpp) in ImGui frames over an offscreen GL
// context: they are drawn again when the picture changes and only then —
// the scene (compared field by field), the size, or the change counter that
// every settings change bumps.
#include <gtest/gtest.h>

#include <cmath>

#include "app/gui/views.hpp"
#include "render/context.hpp"
#include "tests/gui/imgui_frames.hpp"

using namespace telenano;
using namespace telenano::app::gui;

TEST(ViewPanel, RedrawsWhenTheSceneOrASettingChangesAndOnlyThen) {
  const auto context = render::create_headless_context();
  test::ImGuiFrames frames;
  ViewPanel views;
  core::HeightMap map(32, 32, 1e-6, 1e-6);
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c) map.at(c, r) = 10e-9 * std::sin(0.3 * c) * std::cos(0.2 * r);
  views.set_map(map, {});
  core::Scene scene;
  scene.tip = core::TipState{{0.5e-6, 0.5e-6, 12e-9}, 20e-9, false};
  ImVec2 size{600, 400};
  const auto draw = [&] { frames.frame([&] { views.draw(size, scene); }); };
  std::uint64_t expected = 0;
  const auto expect_renders = [&](std::uint64_t more, const char* after) {
    expected += more;
    EXPECT_EQ(views.renders(), expected) << "after " << after;
  };

  draw();
  expect_renders(1, "the first frame");
  draw();
  expect_renders(0, "a frame with nothing changed");
  scene.tip->apex_m.x() += 10e-9;
  draw();
  expect_renders(1, "the tip moved");
  scene.trail.push_back({{0.5e-6, 0.5e-6, 12e-9}, 1.0});
  draw();
  scene.trail.back().age_s = 1.5;  // the trail fades with age: another picture
  draw();
  expect_renders(2, "a trail point came, then aged");
  views.edit_3d().z_range = 2;
  draw();
  expect_renders(1, "edit_3d (z range)");
  views.edit_2d().color_bar = false;  // the setting the hand-kept key had missed
  draw();
  expect_renders(1, "edit_2d (colour bar)");
  const std::array<Eigen::Vector2d, 2> line{Eigen::Vector2d(0.1e-6, 0.1e-6), Eigen::Vector2d(0.9e-6, 0.8e-6)};
  views.set_profile(line);
  draw();
  views.set_profile(line);  // the same overlay again: no change
  draw();
  expect_renders(1, "set_profile twice with the same line");
  views.set_om_large(true);
  draw();
  views.set_om_large(true);
  draw();
  expect_renders(1, "set_om_large twice");
  size = {640, 400};
  draw();
  expect_renders(1, "a new size");
  views.set_om_frame(core::Image(64, 48, 3));
  draw();
  expect_renders(1, "a new OM frame");
  const std::uint64_t serial = views.map_serial();
  views.set_map(map, {});
  EXPECT_EQ(views.map_serial(), serial + 1);
  draw();
  expect_renders(1, "a new map");
  draw();
  expect_renders(0, "nothing changed");
}
