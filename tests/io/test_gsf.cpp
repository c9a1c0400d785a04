// Gwyddion Simple Field .gsf: round trips, prefixed units, and hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "physics/core/error.hpp"
#include "physics/io/gsf.hpp"
#include "tests/common/file_error_of.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// A GSF file from a header body (without the magic line) and float samples.
std::vector<std::uint8_t> gsf_file(const std::string& header_body, std::vector<float> samples) {
  std::string h = "Gwyddion Simple Field 1.0\n" + header_body;
  h.append(4 - h.size() % 4, '\0');
  auto bytes = bytes_of(h);
  for (float f : samples) {
    std::uint8_t b[4];
    std::memcpy(b, &f, 4);
    bytes.insert(bytes.end(), b, b + 4);
  }
  return bytes;
}

std::string error_of(const std::vector<std::uint8_t>& bytes) {
  return test_util::file_error_of([&] { io::read_gsf_bytes(bytes, "x.gsf"); });
}

}  // namespace

TEST(Gsf, RoundTripsSizesOffsetsUnitsTitleAndFloatData) {
  test_util::ScratchDir dir;
  core::HeightMap m = make_map(9, 4);
  m.z_unit = "V";
  m.metadata["Operator"] = "io test";
  io::write_gsf(m, dir.file("m.gsf"));
  const auto file = io::read_gsf(dir.file("m.gsf"));
  ASSERT_EQ(file.channels.size(), 1u);
  EXPECT_EQ(file.format, "gsf");
  const auto& r = file.channels[0];
  // Header numbers are written exactly; samples are float32 (relative 2^-24).
  test_util::expect_same_map(m, r, 6e-8);
  EXPECT_EQ(r.metadata.at("Operator"), "io test");
  for (std::size_t k = 0; k < m.data.size(); ++k) EXPECT_EQ(r.data[k], double(float(m.data[k])));
}

TEST(Gsf, HeaderIsPaddedToAMultipleOfFour) {
  for (const char* title : {"", "a", "ab", "abc", "abcd"}) {
    core::HeightMap m = make_map(2, 2);
    m.title = title;
    const auto bytes = io::gsf_bytes(m);
    EXPECT_EQ(bytes.size() % 4, 0u);
    EXPECT_EQ(io::read_gsf_bytes(bytes, "p.gsf").channels[0].title, title);
  }
}

TEST(Gsf, ScalesPrefixedUnitsToBaseUnits) {
  const auto bytes = gsf_file("XRes = 2\nYRes = 1\nXReal = 100\nYReal = 50\nXOffset = 10\nXYUnits = nm\nZUnits = pA\n",
                              {1.0f, 2.0f});
  const auto m = io::read_gsf_bytes(bytes, "nm.gsf").channels[0];
  EXPECT_DOUBLE_EQ(m.xreal_m, 100e-9);
  EXPECT_DOUBLE_EQ(m.yreal_m, 50e-9);
  EXPECT_DOUBLE_EQ(m.xoff_m, 10e-9);
  EXPECT_EQ(m.xy_unit, "m");
  EXPECT_EQ(m.z_unit, "A");
  EXPECT_DOUBLE_EQ(m.data[1], 2e-12);
}

TEST(Gsf, DefaultsAndExtraKeys) {
  const auto m = io::read_gsf_bytes(gsf_file("XRes=1\n  YRes =  1  \nVendor = acme = 3\n", {5.0f}), "d.gsf").channels[0];
  EXPECT_DOUBLE_EQ(m.xreal_m, 1.0);  // the specification's defaults
  EXPECT_DOUBLE_EQ(m.xoff_m, 0.0);
  EXPECT_EQ(m.metadata.at("Vendor"), "acme = 3");
}

TEST(Gsf, HostileHeadersAreFileErrorsWithOffsets) {
  EXPECT_NE(error_of(bytes_of("Gwyddion Simple Field 2.0\n")).find("at byte 0: not a Gwyddion Simple Field"),
            std::string::npos);
  EXPECT_NE(error_of(gsf_file("YRes = 2\n", {})).find("lacks the mandatory XRes"), std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 2x\nYRes = 1\n", {1, 2})).find("at byte 26: XRes '2x' is not an integer"),
            std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 0\nYRes = 1\n", {})).find("not positive"), std::string::npos);
  // 65536 x 65536 is 2^32 samples: refused before any allocation.
  EXPECT_NE(error_of(gsf_file("XRes = 65536\nYRes = 65536\n", {})).find("exceeds the limit of 2^28"),
            std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 3\nYRes = 1\n", {1, 2})).find("file ends inside the data"), std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 1\nYRes = 1\nXReal = -1\n", {1})).find("not positive and finite"),
            std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 1\nYRes = 1\nXReal = nan\n", {1})).find("not positive and finite"),
            std::string::npos);
  EXPECT_NE(error_of(gsf_file("XRes = 1\nYRes = 1\nno equals sign\n", {1})).find("has no '='"), std::string::npos);
  EXPECT_NE(error_of(bytes_of("Gwyddion Simple Field 1.0\nXRes = 1\n")).find("no NUL terminator"), std::string::npos);
  auto bad_padding = gsf_file("XRes = 1\nYRes = 1\n", {1});
  bad_padding[bad_padding.size() - 5] = 'x';  // the last padding byte
  EXPECT_NE(error_of(bad_padding).find("padding byte is not NUL"), std::string::npos);
}

TEST(Gsf, NonFiniteSamplesAreReported) {
  const auto file =
      io::read_gsf_bytes(gsf_file("XRes = 2\nYRes = 1\n", {1.0f, std::numeric_limits<float>::infinity()}), "inf.gsf");
  ASSERT_EQ(file.warnings.size(), 1u);
  // Header 26 + 18 bytes, padded to 48; the second sample starts at byte 52.
  EXPECT_NE(file.warnings[0].find("1 NaN/Inf sample, the first at byte 52"), std::string::npos) << file.warnings[0];
}

TEST(Gsf, TruncationsAndFlippedBytesNeverCrash) {
  core::HeightMap m = make_map(3, 2);
  m.metadata["Note"] = "x";
  const auto bytes = io::gsf_bytes(m);
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(len));
    EXPECT_THROW(io::read_gsf_bytes(cut, "cut.gsf"), FileError) << "length " << len;
  }
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3000; ++trial) {
    auto mutant = bytes;
    const int flips = 1 + int(rng() % 3);
    for (int n = 0; n < flips; ++n) mutant[rng() % mutant.size()] ^= std::uint8_t(1 + rng() % 255);
    try {
      io::read_gsf_bytes(mutant, "mutant.gsf");
    } catch (const FileError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not a FileError: " << e.what();
    }
  }
}

// Found by fuzz_gsf: control bytes inside a unit string did not survive a
// write; units now come back as clean single-line text.
TEST(Gsf, UnitsWithControlBytesComeBackClean) {
  const auto m = io::read_gsf_bytes(gsf_file("XRes = 1\nYRes = 1\nZUnits = m\x14T\n", {1.0f}), "u.gsf").channels[0];
  EXPECT_EQ(m.z_unit, "m T");
  EXPECT_EQ(io::read_gsf_bytes(io::gsf_bytes(m), "v.gsf").channels[0].z_unit, "m T");
}
