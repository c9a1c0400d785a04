// Gwyddion native .gwy: round trips, the old GWYO magic of real files, and
// hostile input (truncation, flipped bytes, absurd sizes, deep nesting).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "physics/core/error.hpp"
#include "physics/io/byte_writer.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::expect_same_map;
using telenano::test_util::make_map;

namespace {

std::vector<core::HeightMap> two_channels() {
  core::HeightMap topo = make_map(7, 5, 1);
  topo.metadata["Date"] = "2026-12-13";
  topo.metadata["Scan rate"] = "1 Hz";
  core::HeightMap current = make_map(7, 5, 2);
  current.title = "Current";
  current.z_unit = "A";
  for (double& v : current.data) v *= 1e-3;
  return {topo, current};
}

// Parse must either succeed or throw FileError: anything else is a bug.
void expect_file_error_or_success(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  try {
    io::read_gwy_bytes(bytes, "mutant.gwy");
  } catch (const FileError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not a FileError: " << e.what();
  }
}

}  // namespace

TEST(Gwy, RoundTripsChannelsTitlesUnitsOffsetsAndMetadata) {
  test_util::ScratchDir dir;
  core::AfmFile out;
  out.channels = two_channels();
  io::write_gwy(out, dir.file("two.gwy"));
  const core::AfmFile in = io::read_gwy(dir.file("two.gwy"));
  EXPECT_EQ(in.format, "gwy");
  ASSERT_EQ(in.channels.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    expect_same_map(out.channels[k], in.channels[k], 0.0);  // doubles stored as they are
    EXPECT_EQ(out.channels[k].metadata, in.channels[k].metadata);
  }
  EXPECT_TRUE(in.warnings.empty());
}

TEST(Gwy, WritesTheGwypMagicAndAContainer) {
  const auto bytes = io::gwy_bytes(std::vector<core::HeightMap>{make_map(2, 2)});
  ASSERT_GT(bytes.size(), 21u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 17), std::string("GWYPGwyContainer\0", 17));
  // The container's size field covers exactly the rest of the file.
  const std::uint32_t size = bytes[17] | bytes[18] << 8 | bytes[19] << 16 | std::uint32_t(bytes[20]) << 24;
  EXPECT_EQ(size, bytes.size() - 21);
}

TEST(Gwy, ReportsNonFiniteSamplesWithTheirByteOffset) {
  core::HeightMap m = make_map(4, 3);
  m.data[5] = std::numeric_limits<double>::quiet_NaN();
  m.data[9] = std::numeric_limits<double>::infinity();
  const auto bytes = io::gwy_bytes(std::vector<core::HeightMap>{m});
  const auto file = io::read_gwy_bytes(bytes, "nan.gwy");
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("2 NaN/Inf samples"), std::string::npos) << file.warnings[0];
  // The reported offset is where the bytes of sample 5 begin.
  const std::size_t at = std::stoul(file.warnings[0].substr(file.warnings[0].rfind(' ') + 1));
  ASSERT_LE(at + 8, bytes.size());
  double v;
  std::memcpy(&v, bytes.data() + at, 8);
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(std::isnan(file.channels[0].data[5]));
}

// A GWYO file built by hand: container items carry a GLib GType number.
TEST(Gwy, ReadsTheOldGwyoContainerForm) {
  io::ByteWriter w;
  w.raw("GWYO");
  w.cstring("GwyContainer");
  const std::size_t top = w.begin_size();
  w.u32(64);  // G_TYPE_STRING
  w.cstring("/0/data/title");
  w.cstring("Old \xB5 title");  // Latin-1 micro sign
  w.u32(80);  // G_TYPE_OBJECT
  w.cstring("/0/data");
  w.cstring("GwyDataField");
  const std::size_t field = w.begin_size();
  w.cstring("xres"), w.u8('i'), w.i32(2);
  w.cstring("yres"), w.u8('i'), w.i32(1);
  w.cstring("xreal"), w.u8('d'), w.f64(4e-6);
  w.cstring("yreal"), w.u8('d'), w.f64(2e-6);
  w.cstring("si_unit_xy"), w.u8('o'), w.cstring("GwySIUnit");
  const std::size_t unit = w.begin_size();
  w.cstring("unitstr"), w.u8('s'), w.cstring("\xB5m");
  w.end_size(unit);
  w.cstring("data"), w.u8('D'), w.u32(2), w.f64(1e-9), w.f64(-2e-9);
  w.end_size(field);
  w.u32(60);  // G_TYPE_DOUBLE, skipped
  w.cstring("/0/base/min");
  w.f64(1.0);
  w.end_size(top);
  const auto file = io::read_gwy_bytes(w.bytes(), "old.gwy");
  ASSERT_EQ(file.channels.size(), 1u);
  const auto& m = file.channels[0];
  EXPECT_EQ(m.title, "Old \xC2\xB5 title");
  EXPECT_EQ(m.xy_unit, "m");  // prefix dropped, numbers already in metres
  EXPECT_EQ(m.z_unit, "");
  EXPECT_DOUBLE_EQ(m.xreal_m, 4e-6);
  EXPECT_EQ(m.data, (std::vector<double>{1e-9, -2e-9}));
}

TEST(Gwy, ChipGwyAndChipGsfAreTheSameScan) {
  TELENANO_REQUIRE_SAMPLES();
  const auto gwy = io::read_gwy(telenano::test_util::samples_dir() + "/chip.gwy");
  const auto gsf = io::read_gsf(telenano::test_util::samples_dir() + "/chip.gsf");
  ASSERT_EQ(gwy.channels.size(), 1u);
  ASSERT_EQ(gsf.channels.size(), 1u);
  const auto& a = gwy.channels[0];
  const auto& b = gsf.channels[0];
  EXPECT_EQ(a.xres, 300);
  EXPECT_EQ(a.yres, 300);
  EXPECT_EQ(b.xres, 300);
  EXPECT_EQ(b.yres, 300);
  EXPECT_DOUBLE_EQ(a.xreal_m, 8e-5);
  EXPECT_DOUBLE_EQ(a.yreal_m, 8e-5);
  EXPECT_DOUBLE_EQ(b.xreal_m, a.xreal_m);
  EXPECT_DOUBLE_EQ(b.yreal_m, a.yreal_m);
  EXPECT_EQ(a.xy_unit, "m");  // chip.gwy says "µm" and "nm" over numbers in metres
  EXPECT_EQ(a.z_unit, "m");
  EXPECT_EQ(b.xy_unit, "m");
  EXPECT_EQ(b.z_unit, "m");
  ASSERT_EQ(a.data.size(), b.data.size());
  // GSF stores float32: each sample is the double rounded to float, so they
  // agree to float's relative precision 2^-24 (6e-8).
  std::size_t bad = 0;
  for (std::size_t k = 0; k < a.data.size(); ++k)
    if (std::fabs(a.data[k] - b.data[k]) > 6e-8 * std::fabs(a.data[k])) ++bad;
  EXPECT_EQ(bad, 0u);
  EXPECT_NEAR(a.data[0], 1.8e-5, 1e-6);  // first sample, read off the bytes with xxd
}

TEST(Gwy, RejectsWrongMagicAndTopLevelObject) {
  auto error_of = [](std::vector<std::uint8_t> bytes) {
    try {
      io::read_gwy_bytes(bytes, "x.gwy");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({'G', 'W', 'Y', 'Q', 0}).find("x.gwy: at byte 0: not a Gwyddion"), std::string::npos);
  EXPECT_NE(error_of({'G', 'W'}).find("too short"), std::string::npos);
  io::ByteWriter w;
  w.raw("GWYP");
  w.cstring("GwyDataField");
  w.u32(0);
  EXPECT_NE(error_of(w.bytes()).find("at byte 4: top-level object is 'GwyDataField'"), std::string::npos);
}

TEST(Gwy, RefusesDeclaredSizesBeyondTheFileBeforeAllocating) {
  // A data array that claims 2^28 samples in a file of a few hundred bytes.
  auto bytes = io::gwy_bytes(std::vector<core::HeightMap>{make_map(3, 3)});
  const std::string needle("data\0D", 6);
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  const std::size_t count_at = std::size_t(it - bytes.begin()) + needle.size();
  for (std::uint32_t claimed : {std::uint32_t(1) << 28, 0xFFFFFFFFu, 10u}) {
    auto mutant = bytes;
    for (int k = 0; k < 4; ++k) mutant[count_at + std::size_t(k)] = std::uint8_t(claimed >> (8 * k));
    try {
      io::read_gwy_bytes(mutant, "big.gwy");
      ADD_FAILURE() << "accepted a data array of " << claimed;
    } catch (const FileError& e) {
      EXPECT_EQ(e.byte_offset(), count_at) << e.what();
    }
  }
  // The top container claiming more bytes than there are.
  auto mutant = bytes;
  mutant[17] = 0xFF, mutant[18] = 0xFF, mutant[19] = 0xFF, mutant[20] = 0x7F;
  try {
    io::read_gwy_bytes(mutant, "big.gwy");
    ADD_FAILURE() << "accepted a container larger than the file";
  } catch (const FileError& e) {
    EXPECT_EQ(e.byte_offset(), 17u);
    EXPECT_NE(std::string(e.what()).find("declares 2147483647 bytes"), std::string::npos) << e.what();
  }
}

TEST(Gwy, RefusesMoreThan2To28SamplesFromXresAndYres) {
  core::HeightMap m = make_map(2, 2);
  auto bytes = io::gwy_bytes(std::vector<core::HeightMap>{m});
  const std::string needle("xres\0i", 6);
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  const std::size_t at = std::size_t(it - bytes.begin()) + needle.size();
  bytes[at] = 0x00, bytes[at + 1] = 0x00, bytes[at + 2] = 0x00, bytes[at + 3] = 0x40;  // 2^30
  EXPECT_THROW(io::read_gwy_bytes(bytes, "wide.gwy"), FileError);
}

TEST(Gwy, LimitsContainerNesting) {
  // /0/meta holding containers nested 100 deep.
  io::ByteWriter w;
  w.raw("GWYP");
  w.cstring("GwyContainer");
  std::vector<std::size_t> sizes{w.begin_size()};
  w.cstring("/0/meta"), w.u8('o');
  for (int depth = 0; depth < 100; ++depth) {
    w.cstring("GwyContainer");
    sizes.push_back(w.begin_size());
    w.cstring("k"), w.u8('o');
  }
  w.cstring("GwyContainer");
  sizes.push_back(w.begin_size());
  for (auto it = sizes.rbegin(); it != sizes.rend(); ++it) w.end_size(*it);
  try {
    io::read_gwy_bytes(w.bytes(), "deep.gwy");
    ADD_FAILURE() << "accepted 100 nested containers";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than 16"), std::string::npos) << e.what();
  }
}

TEST(Gwy, EveryTruncationIsAFileError) {
  core::AfmFile file;
  file.channels = two_channels();
  const auto bytes = io::gwy_bytes(file.channels);
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(len));
    try {
      io::read_gwy_bytes(cut, "cut.gwy");
      ADD_FAILURE() << "accepted the file truncated to " << len << " bytes";
    } catch (const FileError& e) {
      EXPECT_LE(e.byte_offset(), len) << e.what();
    }
  }
}

TEST(Gwy, FlippedBytesGiveFileErrorsOrValidMaps) {
  const auto bytes = io::gwy_bytes(two_channels());
  // Every byte with every single-bit flip, then seeded multi-byte damage.
  for (std::size_t k = 0; k < bytes.size(); ++k)
    for (int bit = 0; bit < 8; ++bit) {
      auto mutant = bytes;
      mutant[k] ^= std::uint8_t(1u << bit);
      expect_file_error_or_success(mutant, "bit " + std::to_string(bit) + " of byte " + std::to_string(k));
    }
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    auto mutant = bytes;
    for (int n = 0; n < 4; ++n) mutant[rng() % mutant.size()] = std::uint8_t(rng());
    expect_file_error_or_success(mutant, "trial " + std::to_string(trial));
  }
}
