// Gwyddion Simple Field .gsf: round trips, prefixed units, and hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "physics/core/error.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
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

// read_gsf takes a file in pieces (a 256 KiB header read, then the samples
// through a 256 KiB buffer): it must give what read_gsf_bytes gives for the
// same bytes, samples, metadata and refusals alike, wherever the pieces cut
// the header and the data: a header longer than a piece (its NUL in the
// second), a map of several pieces, every cut around those boundaries, and
// flipped bytes.
TEST(Gsf, TheFileReaderInPiecesMatchesTheBufferReader) {
  test_util::ScratchDir dir;
  const std::string path = dir.file("p.gsf");
  const auto same = [&](const std::vector<std::uint8_t>& bytes, const std::string& what) {
    test_util::write_bytes(path, bytes);
    std::string from_file = "no error", from_bytes = "no error";
    core::AfmFile a, b;
    try {
      a = io::read_gsf(path);
    } catch (const FileError& e) {
      from_file = e.what();
    }
    try {
      b = io::read_gsf_bytes(bytes, path);
    } catch (const FileError& e) {
      from_bytes = e.what();
    }
    EXPECT_EQ(from_file, from_bytes) << what;
    if (from_file != "no error" || from_bytes != "no error") return;
    ASSERT_EQ(a.channels.size(), 1u) << what;
    const auto& da = a.channels[0].data;
    const auto& db = b.channels[0].data;
    ASSERT_EQ(da.size(), db.size()) << what;  // bit for bit (the NaN too): one decoding
    EXPECT_EQ(std::memcmp(da.data(), db.data(), da.size() * sizeof(double)), 0) << what;
    EXPECT_EQ(a.channels[0].metadata, b.channels[0].metadata) << what;
    EXPECT_EQ(a.warnings, b.warnings) << what;
  };
  constexpr std::size_t kPiece = std::size_t(256) << 10;
  core::HeightMap big = make_map(300, 500);  // 600 000 bytes of samples: three pieces
  big.at(7, 400) = std::numeric_limits<double>::quiet_NaN();  // reported at the same byte
  const auto big_bytes = io::gsf_bytes(big);
  core::HeightMap long_header = make_map(20, 10);
  long_header.metadata["Note"] = std::string(kPiece + 100, 'n');
  const auto long_bytes = io::gsf_bytes(long_header);
  same(big_bytes, "300x500");
  same(long_bytes, "a header longer than a piece");
  for (const auto* bytes : {&big_bytes, &long_bytes})
    for (std::size_t boundary : {kPiece, 2 * kPiece, bytes->size()})
      for (std::size_t len = boundary - 6; len <= boundary + 6 && len < bytes->size(); ++len)
        same({bytes->begin(), bytes->begin() + std::ptrdiff_t(len)}, "cut at " + std::to_string(len));
  std::mt19937 rng(5);
  const auto small = io::gsf_bytes(make_map(5, 3));
  for (int trial = 0; trial < 200; ++trial) {
    auto mutant = small;
    mutant[rng() % mutant.size()] ^= std::uint8_t(1 + rng() % 255);
    same(mutant, "trial " + std::to_string(trial));
  }
}

// Found by fuzz_gsf: control bytes inside a unit string did not survive a
// write; units now come back as clean single-line text.
TEST(Gsf, UnitsWithControlBytesComeBackClean) {
  const auto m = io::read_gsf_bytes(gsf_file("XRes = 1\nYRes = 1\nZUnits = m\x14T\n", {1.0f}), "u.gsf").channels[0];
  EXPECT_EQ(m.z_unit, "m T");
  EXPECT_EQ(io::read_gsf_bytes(io::gsf_bytes(m), "v.gsf").channels[0].z_unit, "m T");
}

// `telenano convert A.gsf B.gwy` streams: GsfSampleReader's blocks go to
// write_gwy_streamed as they are decoded, no map held. The file must be
// byte for byte what the whole-map writer makes of read_gsf's map (gwy_bytes
// and write_gwy), and the warnings the same, for maps of one block and of
// many (blocks of 32768 values cut across the 256 KiB reads), a header
// longer than a read, NaN samples and a prefixed z unit (scaled on decoding).
TEST(Gsf, StreamedToGwyIsByteIdenticalToTheWholeMapWriter) {
  test_util::ScratchDir dir;
  core::HeightMap big = make_map(300, 501);  // 150 300 samples: 4.6 blocks, 2.3 reads
  big.title = "streamed";
  big.z_unit = "V";
  big.metadata["Operator"] = "io test";
  big.at(7, 400) = std::numeric_limits<double>::quiet_NaN();
  big.at(299, 500) = std::numeric_limits<double>::infinity();
  core::HeightMap long_header = make_map(20, 10);
  long_header.metadata["Note"] = std::string((std::size_t(256) << 10) + 100, 'n');
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> inputs = {
      {"300x501", io::gsf_bytes(big)},
      {"a header longer than a read", io::gsf_bytes(long_header)},
      {"1x1", io::gsf_bytes(make_map(1, 1))},
      {"nm", gsf_file("XRes = 2\nYRes = 1\nZUnits = nm\nTitle = t\n", {1.5f, -2.25f})}};
  for (const auto& [what, bytes] : inputs) {
    const std::string in = dir.file("in.gsf"), out = dir.file("out.gwy"), whole = dir.file("whole.gwy");
    test_util::write_bytes(in, bytes);
    io::GsfSampleReader reader(in);
    io::write_gwy_streamed(reader.channel(), out, [&](std::span<double> b) { return reader.read(b); });
    const core::AfmFile streamed = reader.finish();
    const core::AfmFile read = io::read_gsf(in);
    io::write_gwy(read, whole);
    EXPECT_EQ(test_util::read_bytes(out), io::gwy_bytes(read.channels)) << what;
    EXPECT_EQ(test_util::read_bytes(out), test_util::read_bytes(whole)) << what;
    EXPECT_EQ(streamed.warnings, read.warnings) << what;
    EXPECT_TRUE(streamed.channels.at(0).data.empty()) << what;  // nothing held
    EXPECT_EQ(streamed.warnings.size(), what == "300x501" ? 1u : 0u) << what;  // the NaN and the Inf, one line
  }
}

// A stream that fails part-way (a .gsf changed while read; here the source
// throws after two blocks) leaves the old output whole and no other file.
TEST(Gsf, AStreamThatFailsLeavesTheOldOutputAndNoTemporaryFile) {
  test_util::ScratchDir dir;
  const std::string in = dir.file("in.gsf"), out = dir.file("out.gwy");
  test_util::write_bytes(in, io::gsf_bytes(make_map(300, 501)));
  test_util::write_bytes(out, bytes_of("the old file"));
  io::GsfSampleReader reader(in);
  int blocks = 0;
  EXPECT_THROW(io::write_gwy_streamed(reader.channel(), out,
                                      [&](std::span<double> b) {
                                        if (++blocks > 2) throw FileError(in, "changed while it was read");
                                        return reader.read(b);
                                      }),
               FileError);
  EXPECT_EQ(test_util::read_bytes(out), bytes_of("the old file"));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2u);  // in.gsf and out.gwy: the temporary file is gone
}
