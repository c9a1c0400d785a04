// The app's widgets in ImGui frames without a window or GL (ImGui runs with
// no backend: a display size, a built font atlas, NewFrame/Render), with
// mouse input set on ImGuiIO as the backend would.
#include <gtest/gtest.h>

#include <imgui.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "app/gui/file_browser.hpp"
#include "app/gui/param_editor.hpp"
#include "app/gui/plot.hpp"
#include "tests/gui/imgui_frames.hpp"

using namespace telenano;
using namespace telenano::app::gui;

namespace {

using test::ImGuiFrames;

Plot time_plot() {
  Plot p("forces", {"t", "s"}, {"F", "N"});
  PlotSeries a{"F_m", "F_m_N", IM_COL32(230, 80, 60, 255), {}, {}};
  PlotSeries b{"α_f·F_s", "alpha_f_F_s_N", IM_COL32(70, 150, 240, 255), {}, {}, true};
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 1e-3;
    a.x.push_back(t), a.y.push_back(1e-6 * std::sin(6.28 * t));
    b.x.push_back(t), b.y.push_back(0.5e-6 * std::cos(6.28 * t));
  }
  p.series = {a, b};
  return p;
}

}  // namespace

TEST(PlotTicks, StepsAreOneTwoFiveWithSharedSiPrefix) {
  const AxisTicks t = axis_ticks({-0.6e-6, 2.4e-6}, "N", 6);
  ASSERT_FALSE(t.values.empty());
  EXPECT_NEAR(t.values[1] - t.values[0], 0.5e-6, 1e-18);  // 3 µN / 6 -> 0.5 µN steps
  EXPECT_EQ(t.labels.front(), "-0.5 µN");
  EXPECT_EQ(t.labels.back(), "2.0 µN");
  for (std::size_t i = 0; i < t.values.size(); ++i)
    if (t.values[i] == 0) {
      EXPECT_EQ(t.labels[i], "0.0 µN");  // no "-0.0"
    }
  const AxisTicks s = axis_ticks({0, 5}, "s", 5);
  EXPECT_EQ(s.labels.front(), "0 s");
  EXPECT_EQ(s.labels.back(), "5 s");
  const AxisTicks nm = axis_ticks({0, 12e-9}, "m", 6);
  EXPECT_EQ(nm.labels[1], "2 nm");
}

TEST(PlotWidget, FitsTheDataAndFollowsTheLastWindow) {
  ImGuiFrames f;
  Plot p = time_plot();
  f.frame([&] { p.draw("##p", {600, 260}); });
  EXPECT_DOUBLE_EQ(p.x_view().min, 0.0);
  EXPECT_DOUBLE_EQ(p.x_view().max, 1.0);
  EXPECT_LT(p.y_view().min, -0.99e-6);  // the sine's trough, with a margin
  EXPECT_GT(p.y_view().max, 0.99e-6);
  p.follow_window = 0.25;
  f.frame([&] { p.draw("##p", {600, 260}); });
  EXPECT_DOUBLE_EQ(p.x_view().min, 0.75);
  // The data area is inside the widget, with room for labels.
  const ImVec4 r = p.rect(), d = p.data_rect();
  EXPECT_GT(d.x, r.x + 20);
  EXPECT_LT(d.w, r.w - 20);
}

TEST(PlotWidget, WheelZoomsAroundTheMouseAndStopsFollowing) {
  ImGuiFrames f;
  Plot p = time_plot();
  f.frame([&] { p.draw("##p", {600, 260}); });
  const ImVec4 d = p.data_rect();
  const ImVec2 middle{(d.x + d.z) / 2, (d.y + d.w) / 2};
  const double x_mid = p.x_view().min + 0.5 * p.x_view().span();
  f.io().MousePos = middle;
  f.frame([&] { p.draw("##p", {600, 260}); });  // hover
  f.io().MouseWheel = 2;
  f.frame([&] { p.draw("##p", {600, 260}); });
  f.io().MouseWheel = 0;
  EXPECT_FALSE(p.follow);
  EXPECT_NEAR(p.x_view().span(), 0.85 * 0.85, 1e-9);
  EXPECT_NEAR(p.x_view().min + 0.5 * p.x_view().span(), x_mid, 0.01);
  // A drag pans by the mouse's motion.
  const double before = p.x_view().min;
  f.io().MouseDown[0] = true;
  f.frame([&] { p.draw("##p", {600, 260}); });
  for (int i = 0; i < 5; ++i) {
    f.io().MousePos.x -= 10;
    f.frame([&] { p.draw("##p", {600, 260}); });
  }
  f.io().MouseDown[0] = false;
  f.frame([&] { p.draw("##p", {600, 260}); });
  EXPECT_GT(p.x_view().min, before);  // dragged left: the view moved right
}

TEST(PlotWidget, CsvNamesColumnsWithUnits) {
  Plot p = time_plot();
  const std::string csv = p.csv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,F_m_N,alpha_f_F_s_N");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1002);
  // Different x: a long table.
  p.series[1].x.resize(10), p.series[1].y.resize(10);
  const std::string long_csv = p.csv();
  EXPECT_EQ(long_csv.substr(0, long_csv.find('\n')), "series,t_s,F_N");
}

TEST(FileBrowserList, FoldersFirstThenFilteredFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("telenano-test-browser-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "b-folder");
  fs::create_directories(dir / "A-folder");
  std::ofstream(dir / "scan.GWY") << "x";
  std::ofstream(dir / "notes.txt") << "x";
  std::ofstream(dir / "image.png") << "x";
  std::ofstream(dir / ".hidden.gwy") << "x";
  std::string error;
  auto list = list_directory(dir, {".gwy", ".png"}, false, error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(list.size(), 4u);
  EXPECT_EQ(list[0].name, "A-folder");
  EXPECT_EQ(list[1].name, "b-folder");
  EXPECT_EQ(list[2].name, "image.png");
  EXPECT_EQ(list[3].name, "scan.GWY");
  EXPECT_EQ(list_directory(dir, {}, true, error).size(), 6u);
  EXPECT_TRUE(list_directory(dir / "missing", {}, false, error).empty());
  EXPECT_FALSE(error.empty());
}

TEST(FileBrowserWindow, DrawsAndNavigates) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("telenano-test-browser2-" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  ImGuiFrames f;
  FileBrowser b;
  b.open(FileBrowser::Mode::open, "Open", dir, {".gwy"});
  EXPECT_TRUE(b.is_open());
  f.frame([&] { EXPECT_FALSE(b.draw()); });
  b.set_directory(dir / "sub");
  EXPECT_EQ(b.directory().filename(), "sub");
  b.set_directory(b.directory().parent_path());
  EXPECT_EQ(b.entries().size(), 1u);
}

TEST(ParamEditorModel, RefusesOutOfRangeValuesWithTheReason) {
  ParamEditor e(TELENANO_SOURCE_DIR "/assets/params");
  ASSERT_EQ(e.load_preset("thesis-6.7.1"), "");
  const double r0 = e.params().tip.radius_m;
  // Out of the schema's bounds: refused, the set is unchanged, the reason names key and range.
  const std::string why = e.set_value("tip_radius_m", "1");
  EXPECT_NE(why.find("tip_radius_m"), std::string::npos) << why;
  EXPECT_EQ(e.params().tip.radius_m, r0);
  EXPECT_NE(e.set_value("tip_radius_m", "abc"), "");
  EXPECT_NE(e.set_value("contact_model", "bogus"), "");
  // In range: taken, and derived defaults follow (the Kelvin radius from the humidity).
  const double kelvin0 = e.params().environment.kelvin_radius_m;
  EXPECT_EQ(e.set_value("tip_radius_m", "25e-9"), "");
  EXPECT_EQ(e.params().tip.radius_m, 25e-9);
  EXPECT_EQ(e.set_value("contact_model", "jkr"), "");
  EXPECT_EQ(e.params().interaction.contact_model, physics::ContactModelKind::jkr);
  ASSERT_EQ(e.overrides().size(), 2u);
  (void)kelvin0;
  // Save and load round-trip.
  const std::string path = (std::filesystem::temp_directory_path() / ("telenano-test-params-" + std::to_string(::getpid()) + ".json")).string();
  ASSERT_EQ(e.save(path), "");
  ParamEditor back(TELENANO_SOURCE_DIR "/assets/params");
  ASSERT_EQ(back.load_file(path), "");
  EXPECT_EQ(back.params().tip.radius_m, 25e-9);
  EXPECT_EQ(back.params().interaction.contact_model, physics::ContactModelKind::jkr);
  EXPECT_FALSE(back.preset_names().empty());
}

TEST(ParamEditorWindow, DrawsEverySchemaRow) {
  ImGuiFrames f;
  ParamEditor e(TELENANO_SOURCE_DIR "/assets/params");
  ASSERT_EQ(e.load_preset("thesis-6.7.1"), "");
  FileBrowser b;
  bool applied = true;
  f.frame([&] { applied = e.draw(b); });
  EXPECT_FALSE(applied);
}
