// The dispatcher: formats chosen by content and extension.
#include <gtest/gtest.h>

#include "physics/core/error.hpp"
#include "physics/io/native.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

TEST(Native, WritesAndReadsEachFormatByExtension) {
  test_util::ScratchDir dir;
  const core::HeightMap m = make_map(5, 3);
  for (const char* name : {"a.gwy", "a.GSF", "a.txt"}) {
    io::write_native(m, dir.file(name));
    const auto file = io::read_native(dir.file(name));
    ASSERT_EQ(file.channels.size(), 1u) << name;
    EXPECT_EQ(file.channels[0].xres, 5) << name;
    EXPECT_DOUBLE_EQ(file.channels[0].xoff_m, m.xoff_m) << name;
  }
  EXPECT_EQ(io::read_native(dir.file("a.gwy")).format, "gwy");
  EXPECT_EQ(io::read_native(dir.file("a.GSF")).format, "gsf");
  EXPECT_EQ(io::read_native(dir.file("a.txt")).format, "txt");
}

TEST(Native, DetectsByMagicBeforeExtension) {
  test_util::ScratchDir dir;
  io::write_native(make_map(2, 2), dir.file("really.gwy"));
  std::filesystem::rename(dir.file("really.gwy"), dir.file("misnamed.txt"));
  EXPECT_EQ(io::detect_native_format(dir.file("misnamed.txt")), io::NativeFormat::kGwy);
  EXPECT_EQ(io::read_native(dir.file("misnamed.txt")).format, "gwy");
}

TEST(Native, CsvIsWriteOnlyAndUnknownFormatsAreFileErrors) {
  test_util::ScratchDir dir;
  io::write_native(make_map(2, 2), dir.file("a.csv"));
  EXPECT_NE(test_util::read_bytes(dir.file("a.csv")).size(), 0u);
  EXPECT_THROW(io::read_native(dir.file("a.csv")), FileError);
  test_util::write_bytes(dir.file("a.bin"), {1, 2, 3});
  EXPECT_EQ(io::detect_native_format(dir.file("a.bin")), std::nullopt);
  EXPECT_THROW(io::read_native(dir.file("a.bin")), FileError);
  EXPECT_THROW(io::read_native(dir.file("missing.gwy")), FileError);
  EXPECT_THROW(io::read_native(dir.path().string()), FileError);  // a directory
}

TEST(Native, SeveralChannelsNeedGwy) {
  test_util::ScratchDir dir;
  core::AfmFile file;
  file.channels = {make_map(2, 2, 1), make_map(2, 2, 2)};
  io::write_native(file, dir.file("both.gwy"));
  EXPECT_EQ(io::read_native(dir.file("both.gwy")).channels.size(), 2u);
  EXPECT_THROW(io::write_native(file, dir.file("both.gsf")), InputError);
  EXPECT_THROW(io::write_native(file.channels[0], dir.file("x.png")), InputError);
}
