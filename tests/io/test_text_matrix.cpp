// Plain-text matrices in Gwyddion's ASCII export form.
#include <gtest/gtest.h>

#include <random>

#include "physics/core/error.hpp"
#include "physics/io/text_matrix.hpp"
#include "tests/common/file_error_of.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {
std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }
core::HeightMap parse(const std::string& text) {
  return io::read_text_matrix_bytes(bytes_of(text), "m.txt").channels.at(0);
}
std::string error_of(const std::string& text) {
  return test_util::file_error_of([&] { io::read_text_matrix_bytes(bytes_of(text), "m.txt"); });
}
}  // namespace

TEST(TextMatrix, RoundTripsExactly) {
  test_util::ScratchDir dir;
  core::HeightMap m = make_map(6, 4);
  m.metadata["Instrument"] = "virtual";
  io::write_text_matrix(m, dir.file("m.txt"));
  const auto file = io::read_text_matrix(dir.file("m.txt"));
  EXPECT_EQ(file.format, "txt");
  test_util::expect_same_map(m, file.channels.at(0), 0.0);  // shortest round-trip text
  EXPECT_EQ(file.channels[0].metadata, m.metadata);
}

TEST(TextMatrix, ReadsGwyddionAsciiExport) {
  // As Gwyddion writes it: prefixed sizes, tab separators, values in metres.
  const auto m = parse(
      "# Channel: Height\n# Width: 80.000 \xC2\xB5m\n# Height: 40.000 \xC2\xB5m\n# Value units: m\n"
      "1.5e-09\t2e-09\t-3e-09\t\n4e-09\t5e-09\t6e-09\t\n");
  EXPECT_EQ(m.title, "Height");
  EXPECT_EQ(m.xres, 3);
  EXPECT_EQ(m.yres, 2);
  EXPECT_DOUBLE_EQ(m.xreal_m, 80e-6);
  EXPECT_DOUBLE_EQ(m.yreal_m, 40e-6);
  EXPECT_EQ(m.xy_unit, "m");
  EXPECT_EQ(m.z_unit, "m");
  EXPECT_DOUBLE_EQ(m.at(2, 0), -3e-9);
  EXPECT_DOUBLE_EQ(m.at(0, 1), 4e-9);
}

TEST(TextMatrix, ScalesPrefixedValueUnits) {
  const auto m = parse("# Width: 10 nm\n# Height: 5nm\n# Value units: nm\r\n1 2\r\n");
  EXPECT_DOUBLE_EQ(m.xreal_m, 10e-9);
  EXPECT_DOUBLE_EQ(m.yreal_m, 5e-9);
  EXPECT_EQ(m.z_unit, "m");
  EXPECT_DOUBLE_EQ(m.at(1, 0), 2e-9);
}

TEST(TextMatrix, ErrorsNameTheByteOffset) {
  const std::string head = "# Width: 1 m\n# Height: 1 m\n";  // 27 bytes
  EXPECT_NE(error_of(head + "1 2\n3\n").find("m.txt: at byte 31: row 1 has 1 values, the first row has 2"),
            std::string::npos);
  EXPECT_NE(error_of(head + "1 abc\n").find("at byte 29: 'abc' is not a number"), std::string::npos);
  EXPECT_NE(error_of("1 2\n").find("no '# Width:' header line"), std::string::npos);
  EXPECT_NE(error_of(head).find("no data rows"), std::string::npos);
  EXPECT_NE(error_of(std::string("# Width: 1 m\n\0", 14)).find("at byte 13: NUL byte"), std::string::npos);
  EXPECT_NE(error_of("# Width: wide\n").find("is not a number"), std::string::npos);
  EXPECT_NE(error_of(head + "1e999\n").find("out of range"), std::string::npos);
}

TEST(TextMatrix, ReportsNanAndInf) {
  const auto file = io::read_text_matrix_bytes(bytes_of("# Width: 1 m\n# Height: 1 m\n1 nan inf\n"), "n.txt");
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("2 NaN/Inf samples, the first at byte 29"), std::string::npos) << file.warnings[0];
}

TEST(TextMatrix, TruncationsAndFlippedBytesNeverCrash) {
  const std::string text = io::text_matrix_string(make_map(4, 3));
  std::mt19937 rng(5);
  auto check = [](const std::string& t, const std::string& what) {
    try {
      io::read_text_matrix_bytes(bytes_of(t), "mutant.txt");
    } catch (const FileError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not a FileError: " << e.what();
    }
  };
  for (std::size_t len = 0; len < text.size(); ++len) check(text.substr(0, len), "length " + std::to_string(len));
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = text;
    for (int n = 0; n < 3; ++n) t[rng() % t.size()] = char(rng());
    check(t, "trial " + std::to_string(trial));
  }
}

// Found by fuzz_text_matrix: a metadata key that was a header key behind
// control bytes turned into that key ("Value units") after a write. Keys are
// now cleaned when read, so the file means the same before and after.
TEST(TextMatrix, MetadataKeysAreCleanedOnReadAndNeverShadowHeaderKeys) {
  const std::string text = "# Width: 1 m\n# Height: 1 m\n#\x01\x01 Value units\x02: m\x03\n1 2\n";
  const auto first = io::read_text_matrix_bytes(bytes_of(text), "a.txt").channels.at(0);
  EXPECT_EQ(first.z_unit, "m");
  EXPECT_TRUE(first.metadata.empty());
  const std::string again_text = io::text_matrix_string(first);
  const auto again = io::read_text_matrix_bytes(bytes_of(again_text), "b.txt").channels.at(0);
  EXPECT_EQ(again.z_unit, first.z_unit);
  EXPECT_EQ(again.metadata, first.metadata);
}
