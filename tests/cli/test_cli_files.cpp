// `telenano info` and `telenano convert` through the built binary: the JSON
// contract, exit codes, and one-line errors for bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "physics/core/json.hpp"
#include "physics/io/gwy.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {

using test_cli::slurp;

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(CliFiles, InfoPrintsTheContractedJson) {
  test_util::ScratchDir dir;
  core::AfmFile file;
  file.channels = {make_map(8, 6, 1), make_map(8, 6, 2)};
  file.channels[1].z_unit = "V";
  io::write_gwy(file, dir.file("two.gwy"));
  const test_cli::Result r = test_cli::run({"info", dir.file("two.gwy")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json::Value v = json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [k, _] : v.as_object()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"file", "format", "channels"}));
  EXPECT_EQ(v.find("file")->as_string(), dir.file("two.gwy"));
  EXPECT_EQ(v.find("format")->as_string(), "gwy");
  const auto& channels = v.find("channels")->as_array();
  ASSERT_EQ(channels.size(), 2u);
  std::vector<std::string> ckeys;
  for (const auto& [k, _] : channels[1].as_object()) ckeys.push_back(k);
  EXPECT_EQ(ckeys, (std::vector<std::string>{"index", "id", "title", "xres", "yres", "xreal_m", "yreal_m", "xoff_m",
                                             "yoff_m", "z_unit", "z_min", "z_max", "z_mean", "z_rms"}));
  EXPECT_EQ(channels[1].find("index")->as_number(), 1);
  EXPECT_EQ(channels[1].find("id")->as_number(), 1);  // the file's /1/data
  EXPECT_EQ(channels[1].find("xres")->as_number(), 8);
  EXPECT_EQ(channels[1].find("z_unit")->as_string(), "V");
  EXPECT_DOUBLE_EQ(channels[0].find("xoff_m")->as_number(), file.channels[0].xoff_m);
}

TEST(CliFiles, ChipGwyAndChipGsfGiveTheSameInfo) {
  TELENANO_REQUIRE_SAMPLES();
  const auto a = json::parse(test_cli::run({"info", test_util::samples_dir() + "/chip.gwy"}).out);
  const auto b = json::parse(test_cli::run({"info", test_util::samples_dir() + "/chip.gsf"}).out);
  const auto& ca = a.find("channels")->as_array().at(0);
  const auto& cb = b.find("channels")->as_array().at(0);
  for (const char* key : {"xres", "yres", "xreal_m", "yreal_m", "xoff_m", "yoff_m", "z_min", "z_max", "z_mean",
                          "z_rms"})
    EXPECT_NEAR(ca.find(key)->as_number(), cb.find(key)->as_number(), 1e-7 * std::fabs(ca.find(key)->as_number()))
        << key;
  EXPECT_EQ(ca.find("z_unit")->as_string(), cb.find("z_unit")->as_string());
}

TEST(CliFiles, ConvertWritesEveryFormatAndInfoReadsItBack) {
  test_util::ScratchDir dir;
  io::write_gwy(make_map(10, 4), dir.file("in.gwy"));
  const auto ref = json::parse(test_cli::run({"info", dir.file("in.gwy")}).out).find("channels")->as_array()[0];
  for (const char* ext : {".gwy", ".gsf", ".txt", ".png", ".tif", ".tiff", ".csv"}) {
    const std::string out = dir.file(std::string("out") + ext);
    const test_cli::Result c = test_cli::run({"convert", dir.file("in.gwy"), out});
    ASSERT_EQ(c.status, 0) << ext << ": " << c.err;
    EXPECT_EQ(json::parse(c.out).find("output")->as_string(), out);
    if (std::string(ext) == ".csv") {
      EXPECT_EQ(slurp(out).substr(0, 20), "col,row,x_m,y_m,z_m\n");
      continue;
    }
    const test_cli::Result i = test_cli::run({"info", out});
    ASSERT_EQ(i.status, 0) << ext << ": " << i.err;
    const auto got = json::parse(i.out).find("channels")->as_array()[0];
    for (const char* key : {"xres", "yres", "xreal_m", "yreal_m", "xoff_m", "yoff_m"})
      EXPECT_DOUBLE_EQ(got.find(key)->as_number(), ref.find(key)->as_number()) << ext << " " << key;
    EXPECT_EQ(got.find("z_unit")->as_string(), "m") << ext;
    // Images quantize z to 16 bits; GSF to float32.
    EXPECT_NEAR(got.find("z_mean")->as_number(), ref.find("z_mean")->as_number(), 1e-13) << ext;
  }
}

TEST(CliFiles, ConvertLevelsAndPicksChannels) {
  test_util::ScratchDir dir;
  core::AfmFile file;
  file.channels = {make_map(16, 16, 1), make_map(16, 16, 2)};
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 16; ++c) file.channels[1].at(c, r) += 1e-8 * c + 3e-9 * r + 5e-8;  // a tilted plane
  io::write_gwy(file, dir.file("in.gwy"));
  const test_cli::Result c = test_cli::run({"convert", dir.file("in.gwy"), dir.file("lev.gsf"), "--channel", "1", "--level",
                                   "plane"});
  ASSERT_EQ(c.status, 0) << c.err;
  const auto lev = json::parse(test_cli::run({"info", dir.file("lev.gsf")}).out).find("channels")->as_array()[0];
  EXPECT_NEAR(lev.find("z_mean")->as_number(), 0.0, 1e-15);  // the plane fit removes the mean too
  EXPECT_LT(lev.find("z_max")->as_number(), 1e-8);           // and the 1.5e-7 tilt
  // Without --channel a single-channel format gets channel 0, with a note.
  const test_cli::Result d = test_cli::run({"convert", dir.file("in.gwy"), dir.file("first.txt")});
  EXPECT_EQ(d.status, 0);
  EXPECT_NE(d.err.find("has 2 channels; writing channel 0"), std::string::npos) << d.err;
  // .gwy keeps both.
  test_cli::run({"convert", dir.file("in.gwy"), dir.file("both.gwy"), "--level", "rows"});
  EXPECT_EQ(json::parse(test_cli::run({"info", dir.file("both.gwy")}).out).find("channels")->as_array().size(), 2u);
}

TEST(CliFiles, UsageErrorsExitTwoWithOneLine) {
  test_util::ScratchDir dir;
  io::write_gwy(make_map(4, 4), dir.file("in.gwy"));
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"convert", dir.file("in.gwy"), dir.file("out.gwy"), "--channel", "3"},
           {"convert", dir.file("in.gwy"), dir.file("out.bmp")},
           {"convert", dir.file("in.gwy"), dir.file("out.gwy"), "--level", "sphere"},
           {"info"},
           {"info", dir.file("missing.gwy")}}) {
    const test_cli::Result r = test_cli::run(args);
    EXPECT_EQ(r.status, 2) << args[0] << " " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(test_cli::run({"info", "--help"}).status, 0);
  EXPECT_EQ(test_cli::run({"convert", "--help"}).status, 0);
}

TEST(CliFiles, CorruptFilesGiveOneLineWithFileOffsetAndReason) {
  test_util::ScratchDir dir;
  io::write_gwy(make_map(6, 5), dir.file("good.gwy"));
  for (const char* ext : {".gwy", ".gsf", ".txt", ".png", ".tif"})
    test_cli::run({"convert", dir.file("good.gwy"), dir.file(std::string("good") + ext)});
  // Truncated copies: each must exit 2 with a single line naming the file.
  for (const char* ext : {".gwy", ".gsf", ".png", ".tif"}) {
    auto bytes = test_util::read_bytes(dir.file(std::string("good") + ext));
    bytes.resize(bytes.size() / 2);
    const std::string bad = dir.file(std::string("bad") + ext);
    test_util::write_bytes(bad, bytes);
    if (std::string(ext) == ".png" || std::string(ext) == ".tif")
      std::filesystem::copy_file(dir.file(std::string("good") + ext + ".json"), bad + ".json");
    const test_cli::Result r = test_cli::run({"info", bad});
    EXPECT_EQ(r.status, 2) << ext << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << ext << ": " << r.err;
    EXPECT_EQ(r.err.rfind("telenano info: " + bad + ": ", 0), 0u) << r.err;
    if (std::string(ext) == ".gwy" || std::string(ext) == ".gsf") {
      EXPECT_NE(r.err.find(": at byte "), std::string::npos) << r.err;
    }
  }
  // Randomly damaged copies never crash the binary (exit 0 or 2, never a signal).
  std::mt19937 rng(17);
  for (const char* ext : {".gwy", ".gsf", ".txt"}) {
    const auto bytes = test_util::read_bytes(dir.file(std::string("good") + ext));
    for (int trial = 0; trial < 4; ++trial) {
      auto mutant = bytes;
      for (int n = 0; n < 3; ++n) mutant[rng() % mutant.size()] = std::uint8_t(rng());
      const std::string bad = dir.file(std::string("mut") + ext);
      test_util::write_bytes(bad, mutant);
      const test_cli::Result r = test_cli::run({"info", bad});
      EXPECT_TRUE(r.status == 0 || r.status == 2) << ext << " exit " << r.status << ": " << r.err;
      if (r.status == 2) {
        EXPECT_EQ(lines(r.err), 1u) << r.err;
      }
    }
  }
}
