// `telenano sample` and `telenano demo` through the built binary: the options
// of the contract, their validation (exit 2 and one line on stderr), the
// JSON summary and the files written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "physics/core/json.hpp"
#include "physics/io/native.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
namespace fs = std::filesystem;

namespace {

using test_cli::Result;

class SampleCli : public test_cli::FolderTest {};

}  // namespace

TEST_F(SampleCli, WritesTheScanAndPrintsTheSummary) {
  const Result r = run("sample particles -o p.gwy --pixels 64,48 --size-m 5e-6,4e-6 --count 4 --radius-m 0.4e-6 --seed 3");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("output")->as_string(), "p.gwy");
  EXPECT_EQ(j.find("format")->as_string(), "gwy");
  EXPECT_EQ(j.find("kind")->as_string(), "particles");
  EXPECT_EQ(j.find("mode")->as_string(), "contact");
  EXPECT_EQ(j.find("xres")->as_number(), 64);
  EXPECT_EQ(j.find("yres")->as_number(), 48);
  EXPECT_EQ(j.find("xreal_m")->as_number(), 5e-6);
  EXPECT_EQ(j.find("yreal_m")->as_number(), 4e-6);
  EXPECT_EQ(j.find("tip")->find("radius_m")->as_number(), 30e-9);
  ASSERT_EQ(j.find("particles")->as_array().size(), 4u);
  EXPECT_EQ(j.find("particles")->as_array()[0].find("radius_m")->as_number(), 0.4e-6);
  // The .gwy holds the scan and the true surface.
  const core::AfmFile f = io::read_native((dir_ / "p.gwy").string());
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels[0].xres, 64);
  EXPECT_EQ(f.channels[0].yres, 48);
  EXPECT_NEAR(f.channels[0].xreal_m, 5e-6, 1e-18);
  EXPECT_NEAR(f.channels[1].yreal_m, 4e-6, 1e-18);
  // The same seed gives the same sample; another seed another one.
  EXPECT_EQ(run("sample particles -o p.gwy --pixels 64,48 --size-m 5e-6,4e-6 --count 4 --radius-m 0.4e-6 --seed 3").out,
            r.out);
  EXPECT_NE(run("sample particles -o p.gwy --pixels 64,48 --size-m 5e-6,4e-6 --count 4 --radius-m 0.4e-6 --seed 4").out,
            r.out);
}

TEST_F(SampleCli, EveryKindAndFormat) {
  for (const char* kind : {"flat", "particles", "grating", "digit", "digit:3", "qdots", "mica"}) {
    const Result r = run(std::string("sample ") + kind + " -o k.gsf --pixels 32");
    ASSERT_EQ(r.status, 0) << kind << ": " << r.err;
    EXPECT_EQ(io::read_native((dir_ / "k.gsf").string()).channels.at(0).xres, 32) << kind;
  }
  EXPECT_EQ(json::parse(run("sample digit:3 -o d.txt --pixels 32").out).find("digit")->as_number(), 3);
  const Result csv = run("sample grating -o g.csv --pixels 8 --mode true");
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(test_cli::slurp(dir_ / "g.csv").substr(0, 20), "col,row,x_m,y_m,z_m\n");
  EXPECT_EQ(json::parse(csv.out).find("tip"), nullptr);  // no tip in mode true
}

TEST_F(SampleCli, ExplicitParticlesAndTipOptions) {
  const Result r = run(
      "sample particles -o p.gsf --pixels 64 --size-m 4e-6 --particles-m '1e-6,1e-6,0.5e-6;3e-6,2.5e-6,0.25e-6' "
      "--mode tapping --tip-radius-m 20e-9 --tip-half-angle-deg 15 --noise-m 1e-10 --tilt-deg 1,-0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  const auto& ps = j.find("particles")->as_array();
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[1].find("x_m")->as_number(), 3e-6);
  EXPECT_EQ(ps[1].find("y_m")->as_number(), 2.5e-6);
  EXPECT_EQ(ps[1].find("radius_m")->as_number(), 0.25e-6);
  EXPECT_EQ(j.find("mode")->as_string(), "tapping");
  EXPECT_EQ(j.find("tip")->find("shape")->as_string(), "cone");
  EXPECT_EQ(j.find("tip")->find("half_angle_deg")->as_number(), 15);
  EXPECT_EQ(j.find("tilt_deg")->as_array()[1].as_number(), -0.5);
  EXPECT_EQ(j.find("noise_m")->as_number(), 1e-10);
}

TEST_F(SampleCli, DriftAndLineOffsetOptionsReachTheScan) {
  // Flat sample: vertical drift of 6 nm over the frame is linear in the scan
  // time fraction, so the last row sits (yres-1)/yres of 6 nm above the first
  // (1e-12 m slack for float rounding in the .gsf file).
  const Result d = run("sample flat -o d.gsf --pixels 32 --drift-m 0,0,6e-9");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(json::parse(d.out).find("drift_m")->as_array()[2].as_number(), 6e-9);
  const auto drift = io::read_native((dir_ / "d.gsf").string()).channels.at(0);
  EXPECT_NEAR(drift.at(0, 31) - drift.at(0, 0), 6e-9 * 31.0 / 32.0, 1e-12);
  // Line offsets: every row shifted as a whole; rows differ, pixels in a row don't.
  const Result l = run("sample flat -o l.gsf --pixels 64 --line-offset-m 2e-9");
  ASSERT_EQ(l.status, 0) << l.err;
  const auto lines = io::read_native((dir_ / "l.gsf").string()).channels.at(0);
  double sum = 0, sum2 = 0;
  for (int r = 0; r < lines.yres; ++r) {
    EXPECT_NEAR(lines.at(63, r), lines.at(0, r), 1e-15) << "row " << r;
    sum += lines.at(0, r);
    sum2 += lines.at(0, r) * lines.at(0, r);
  }
  // Sample standard deviation of 64 Gaussian offsets: within 35 % of sigma
  // (more than 3 standard errors of the estimate, 1/sqrt(2*63) = 9 %).
  const double sd = std::sqrt((sum2 - sum * sum / 64) / 63);
  EXPECT_NEAR(sd, 2e-9, 0.7e-9);
  expect_refused("sample flat -o p.gwy --drift-m 1e-9", "--drift-m");
  expect_refused("sample flat -o p.gwy --line-offset-m -1e-9", "--line-offset-m");
}

TEST_F(SampleCli, BadValuesAreRefusedWithOneLine) {
  expect_refused("sample particles -o p.gwy --pixels 1", "--pixels");
  expect_refused("sample particles -o p.gwy --pixels 64.5", "--pixels");
  expect_refused("sample particles -o p.gwy --pixels 64,64,64", "--pixels");
  expect_refused("sample particles -o p.gwy --pixels 8192,8192", "--pixels");
  expect_refused("sample particles -o p.gwy --size-m -1e-6", "--size-m");
  expect_refused("sample particles -o p.gwy --size-m abc", "--size-m");
  expect_refused("sample particles -o p.gwy --mode lateral", "--mode");
  expect_refused("sample particles -o p.gwy --tip-radius-m 0", "--tip-radius-m");
  expect_refused("sample particles -o p.gwy --tip-half-angle-deg 90", "--tip-half-angle-deg");
  expect_refused("sample particles -o p.gwy --mode true --tip-radius-m 1e-8", "--tip-radius-m");
  expect_refused("sample particles -o p.gwy --particles-m '1e-6,2e-6'", "--particles-m");
  expect_refused("sample particles -o p.gwy --particles-m '1e-6,2e-6,x'", "--particles-m");
  expect_refused("sample particles -o p.gwy --particles-m '2e-6,2e-6,1e-6;3e-6,2e-6,1e-6'", "overlaps");
  expect_refused("sample particles -o p.gwy --particles-m '20e-6,2e-6,1e-6'", "outside");
  expect_refused("sample particles -o p.gwy --particles-m '2e-6,2e-6,1e-6' --count 3", "--count");
  expect_refused("sample particles -o p.gwy --count 0", "--count");
  expect_refused("sample particles -o p.gwy --count 500 --radius-m 1e-6", "without overlap");
  expect_refused("sample grating -o p.gwy --count 3", "--count");
  expect_refused("sample particles -o p.gwy --radius-m 1", "--radius-m");
  expect_refused("sample particles -o p.gwy --noise-m -1e-9", "--noise-m");
  expect_refused("sample particles -o p.gwy --tilt-deg 1,2,3", "--tilt-deg");
  expect_refused("sample particles -o p.gwy --tilt-deg 45", "--tilt-deg");
  expect_refused("sample particles -o p.gwy --seed -3", "--seed");
  expect_refused("sample particles -o p.gwy --frobnicate 1", "--frobnicate");
  expect_refused("sample sponge -o p.gwy", "sponge");
  expect_refused("sample digit:12 -o p.gwy", "digit:12");
  expect_refused("sample particles", "-o");
  expect_refused("sample particles -o p.bmp", "p.bmp");
  expect_refused("sample particles -o missing-folder/p.gwy --pixels 8", "missing-folder/p.gwy");
  EXPECT_FALSE(fs::exists(dir_ / "p.gwy"));
}

TEST_F(SampleCli, HelpListsTheOptions) {
  const Result r = run("sample --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--size-m", "--pixels", "--mode", "--tip-radius-m", "--tip-half-angle-deg", "--particles-m",
                          "--count", "--radius-m", "--noise-m", "--tilt-deg", "--seed", "-o"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST_F(SampleCli, ImagesGetTheirSidecar) {
  const Result r = run("sample grating -o g.png --pixels 32");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).find("format")->as_string(), "png");
  EXPECT_TRUE(fs::exists(dir_ / "g.png.json"));
}

TEST_F(SampleCli, DemoWritesTheScanAndPrintsItsInfo) {
  const Result r = run("demo --out-dir results");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("scan")->as_string(), "results/demo-scan.gwy");
  EXPECT_TRUE(fs::exists(dir_ / "results" / "demo-scan.gwy"));
  const auto& channels = j.find("info")->find("channels")->as_array();
  ASSERT_EQ(channels.size(), 2u);
  EXPECT_EQ(channels[0].find("title")->as_string(), "Topography (simulated contact scan)");
  EXPECT_NEAR(channels[0].find("z_max")->as_number(), 2e-6, 1e-9);  // the 1 µm particles' tops
  EXPECT_EQ(run("demo --bogus").status, 2);
}

TEST_F(SampleCli, DilationBenchmarkRuns) {
  const Result r = run("bench dilation --quick");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  const json::Value* d = j.find("dilation");
  ASSERT_NE(d, nullptr);
  for (const char* key : {"sphere_30nm_median_s", "cone_20deg_30nm_median_s", "cone_10deg_10nm_cpu_median_s"})
    EXPECT_GT(d->find(key)->as_number(), 0) << key;
}
