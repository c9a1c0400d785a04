// `telenano info` and `telenano convert` through the built binary: the JSON
// contract, exit codes, and one-line errors for bad files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "physics/io/gwy.hpp"
#include "physics/json.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CliRun telenano_cli(const test_util::ScratchDir& dir, const std::vector<std::string>& args) {
  std::string cmd = quote(TELENANO_BINARY);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(dir.file("stdout")) + " 2>" + quote(dir.file("stderr"));
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(dir.file("stdout"));
  r.err = slurp(dir.file("stderr"));
  return r;
}

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(CliFiles, InfoPrintsTheContractedJson) {
  test_util::ScratchDir dir;
  physics::AfmFile file;
  file.channels = {make_map(8, 6, 1), make_map(8, 6, 2)};
  file.channels[1].z_unit = "V";
  io::write_gwy(file, dir.file("two.gwy"));
  const CliRun r = telenano_cli(dir, {"info", dir.file("two.gwy")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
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
  EXPECT_EQ(ckeys, (std::vector<std::string>{"index", "title", "xres", "yres", "xreal_m", "yreal_m", "xoff_m",
                                             "yoff_m", "z_unit", "z_min", "z_max", "z_mean", "z_rms"}));
  EXPECT_EQ(channels[1].find("index")->as_number(), 1);
  EXPECT_EQ(channels[1].find("xres")->as_number(), 8);
  EXPECT_EQ(channels[1].find("z_unit")->as_string(), "V");
  EXPECT_DOUBLE_EQ(channels[0].find("xoff_m")->as_number(), file.channels[0].xoff_m);
}

TEST(CliFiles, ChipGwyAndChipGsfGiveTheSameInfo) {
  TELENANO_REQUIRE_SAMPLES();
  test_util::ScratchDir dir;
  const auto a = json::parse(telenano_cli(dir, {"info", test_util::samples_dir() + "/chip.gwy"}).out);
  const auto b = json::parse(telenano_cli(dir, {"info", test_util::samples_dir() + "/chip.gsf"}).out);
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
  const auto ref = json::parse(telenano_cli(dir, {"info", dir.file("in.gwy")}).out).find("channels")->as_array()[0];
  for (const char* ext : {".gwy", ".gsf", ".txt", ".png", ".tif", ".tiff", ".csv"}) {
    const std::string out = dir.file(std::string("out") + ext);
    const CliRun c = telenano_cli(dir, {"convert", dir.file("in.gwy"), out});
    ASSERT_EQ(c.exit_code, 0) << ext << ": " << c.err;
    EXPECT_EQ(json::parse(c.out).find("output")->as_string(), out);
    if (std::string(ext) == ".csv") {
      EXPECT_EQ(slurp(out).substr(0, 20), "col,row,x_m,y_m,z_m\n");
      continue;
    }
    const CliRun i = telenano_cli(dir, {"info", out});
    ASSERT_EQ(i.exit_code, 0) << ext << ": " << i.err;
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
  physics::AfmFile file;
  file.channels = {make_map(16, 16, 1), make_map(16, 16, 2)};
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 16; ++c) file.channels[1].at(c, r) += 1e-8 * c + 3e-9 * r + 5e-8;  // a tilted plane
  io::write_gwy(file, dir.file("in.gwy"));
  const CliRun c = telenano_cli(dir, {"convert", dir.file("in.gwy"), dir.file("lev.gsf"), "--channel", "1", "--level",
                                   "plane"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto lev = json::parse(telenano_cli(dir, {"info", dir.file("lev.gsf")}).out).find("channels")->as_array()[0];
  EXPECT_NEAR(lev.find("z_mean")->as_number(), 0.0, 1e-15);  // the plane fit removes the mean too
  EXPECT_LT(lev.find("z_max")->as_number(), 1e-8);           // and the 1.5e-7 tilt
  // Without --channel a single-channel format gets channel 0, with a note.
  const CliRun d = telenano_cli(dir, {"convert", dir.file("in.gwy"), dir.file("first.txt")});
  EXPECT_EQ(d.exit_code, 0);
  EXPECT_NE(d.err.find("has 2 channels; writing channel 0"), std::string::npos) << d.err;
  // .gwy keeps both.
  telenano_cli(dir, {"convert", dir.file("in.gwy"), dir.file("both.gwy"), "--level", "rows"});
  EXPECT_EQ(json::parse(telenano_cli(dir, {"info", dir.file("both.gwy")}).out).find("channels")->as_array().size(), 2u);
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
    const CliRun r = telenano_cli(dir, args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(telenano_cli(dir, {"info", "--help"}).exit_code, 0);
  EXPECT_EQ(telenano_cli(dir, {"convert", "--help"}).exit_code, 0);
}

TEST(CliFiles, CorruptFilesGiveOneLineWithFileOffsetAndReason) {
  test_util::ScratchDir dir;
  io::write_gwy(make_map(6, 5), dir.file("good.gwy"));
  for (const char* ext : {".gwy", ".gsf", ".txt", ".png", ".tif"})
    telenano_cli(dir, {"convert", dir.file("good.gwy"), dir.file(std::string("good") + ext)});
  // Truncated copies: each must exit 2 with a single line naming the file.
  for (const char* ext : {".gwy", ".gsf", ".png", ".tif"}) {
    auto bytes = test_util::read_bytes(dir.file(std::string("good") + ext));
    bytes.resize(bytes.size() / 2);
    const std::string bad = dir.file(std::string("bad") + ext);
    test_util::write_bytes(bad, bytes);
    if (std::string(ext) == ".png" || std::string(ext) == ".tif")
      std::filesystem::copy_file(dir.file(std::string("good") + ext + ".json"), bad + ".json");
    const CliRun r = telenano_cli(dir, {"info", bad});
    EXPECT_EQ(r.exit_code, 2) << ext << ": " << r.err;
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
      const CliRun r = telenano_cli(dir, {"info", bad});
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << ext << " exit " << r.exit_code << ": " << r.err;
      if (r.exit_code == 2) {
        EXPECT_EQ(lines(r.err), 1u) << r.err;
      }
    }
  }
}
