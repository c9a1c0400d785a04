// `telenano snapshot` through the built binary: the JSON line, the PNG it
// writes, and refusals with exit 2 and one line on stderr. Runs headless.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/edge/png_file.hpp"
#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
namespace fs = std::filesystem;

namespace {

using test_cli::Result;

// No DISPLAY: the command must not need one.
class SnapshotCli : public test_cli::FolderTest {
 protected:
  SnapshotCli() { env_ = "env -u DISPLAY"; }
  // Exit status and stderr only; stdout is not looked at.
  void expect_refused(const std::string& args, const std::string& needle) {
    test_cli::expect_one_line_refusal(run(args), args, needle);
  }
};

}  // namespace

TEST_F(SnapshotCli, SampleToPngWithJsonLine) {
  const Result r = run("snapshot --sample particles --pixels 96 -o p.png --width 200 --height 150 --tip-m 5e-6,5e-6");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("output")->as_string(), "p.png");
  EXPECT_EQ(j.find("width")->as_number(), 200);
  EXPECT_EQ(j.find("height")->as_number(), 150);
  EXPECT_EQ(j.find("view")->as_string(), "3d");
  EXPECT_FALSE(j.find("renderer")->as_string().empty());
  EXPECT_GT(j.find("ms")->as_number(), 0);
  const core::Image img = edge::read_png((dir_ / "p.png").string());
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 150);
}

TEST_F(SnapshotCli, EveryViewOfAFile) {
  ASSERT_EQ(run("sample grating --pixels 64 -o g.gsf").status, 0);
  for (const char* view : {"2d", "om", "composite"}) {
    const Result r = run(std::string("snapshot g.gsf -o ") + view + ".png --view " + view +
                            " --width 240 --height 160 --colormap uniform --level plane");
    ASSERT_EQ(r.status, 0) << view << ": " << r.err;
    EXPECT_EQ(json::parse(r.out).find("view")->as_string(), view);
    EXPECT_TRUE(fs::exists(dir_ / (std::string(view) + ".png")));
  }
}

TEST_F(SnapshotCli, RefusesBadUsage) {
  expect_refused("snapshot --sample flat", "-o OUT.png is required");
  expect_refused("snapshot a.gsf --sample flat -o x.png", "either FILE or --sample");
  expect_refused("snapshot -o x.png", "either FILE or --sample");
  expect_refused("snapshot --sample flat -o x.png --view 4d", "--view");
  expect_refused("snapshot --sample flat -o x.png --colormap jet", "jet");
  expect_refused("snapshot --sample flat -o x.png --width 0", "--width");
  expect_refused("snapshot missing.gsf -o x.png", "missing.gsf");
  expect_refused("snapshot missing.gsf -o x.png --count 3", "--count applies to --sample only");
  expect_refused("snapshot missing.gsf -o x.png --drift-m 1e-8,0", "--drift-m applies to --sample only");
  expect_refused("snapshot missing.gsf -o x.png --line-offset-m 1e-9", "--line-offset-m applies to --sample only");
  expect_refused("snapshot missing.gsf -o x.png --tip-radius-m 1e-8", "--tip-radius-m applies to --sample only");
  expect_refused("snapshot --sample flat -o no/such/dir/x.png", "does not exist");
}

// The same picture through EGL surfaceless and OSMesa (both llvmpipe here):
// the context is behind an interface and the renderer does not care which.
// Skipped where EGL's surfaceless platform is missing.
TEST_F(SnapshotCli, EglAndOsmesaDrawTheSamePicture) {
  const std::string common = "snapshot --sample particles --pixels 64 --width 160 --height 120 --msaa 0";
  const Result egl = run(common + " -o egl.png --gl egl");
  if (egl.status != 0) GTEST_SKIP() << "no EGL here: " << egl.err;
  const Result osmesa = run(common + " -o osmesa.png --gl osmesa");
  ASSERT_EQ(osmesa.status, 0) << osmesa.err;
  EXPECT_EQ(json::parse(egl.out).find("gl_context")->as_string(), "egl-surfaceless");
  EXPECT_EQ(json::parse(osmesa.out).find("gl_context")->as_string(), "osmesa");
  const core::Image a = edge::read_png((dir_ / "egl.png").string()), b = edge::read_png((dir_ / "osmesa.png").string());
  EXPECT_LT(core::fraction_differing(a, b, 8), 0.01);
}

// The demo (the headless main job) also renders its composite view.
TEST_F(SnapshotCli, DemoWritesItsViews) {
  const Result r = run("demo --out-dir out");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  ASSERT_TRUE(j.find("views") && j.find("views")->is_object()) << r.out;
  EXPECT_EQ(j.find("views")->find("output")->as_string(), "out/demo-views.png");
  const core::Image img = edge::read_png((dir_ / "out" / "demo-views.png").string());
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 800);
}

// `telenano bench render --quick` runs and reports the figures of the issue
// (speed itself is a benchmark, not a test: only the picture match and the
// triangle saving are checked here).
TEST_F(SnapshotCli, BenchRenderQuickRuns) {
  const Result r = run("bench render --quick");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value all = json::parse(r.out);
  const json::Value* b = all.find("render");
  ASSERT_TRUE(b) << r.out;
  const json::Value* c = b->find("contact_scan_1024");
  ASSERT_TRUE(c) << r.out;
  for (const char* key : {"naive_ms_median", "lod_ms_median", "speedup", "pixels_differing_over_8_fraction"})
    EXPECT_TRUE(c->find(key) && c->find(key)->is_number()) << key;
  EXPECT_LT(c->find("pixels_differing_over_8_fraction")->as_number(), 0.01);
  EXPECT_LT(c->find("lod_triangles")->as_number(), 0.2 * c->find("naive_triangles")->as_number());
  EXPECT_GT(b->find("large_map_load_ms")->as_number(), 0);
}

TEST_F(SnapshotCli, TooSmallMapIsBadInput) {
  ASSERT_EQ(run("sample flat --pixels 2 -o tiny.gsf").status, 0);
  // A 1-sample-wide map as a text matrix: readable, but not drawable.
  std::ofstream(dir_ / "line.txt") << "# Width: 1 µm\n# Height: 3 µm\n# Value units: m\n1e-9\n2e-9\n3e-9\n";
  expect_refused("snapshot line.txt -o x.png", "at least 2x2");
  EXPECT_EQ(run("snapshot tiny.gsf -o x.png --width 64 --height 48").status, 0);
}
