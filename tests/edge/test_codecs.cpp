// telenano's own PNG and TIFF codecs (libpng, libtiff; no OpenCV codec
// stack): the files they write are byte for byte what OpenCV 4.6's imwrite
// wrote (the references in data/ were written by telenano before the
// change, from data/grating-16x8.gwy, and the render goldens by its old
// write_png), every decoded picture has the same pixels, and damaged images
// are one FileError whatever libpng and libtiff think of them.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "app/edge/image_io.hpp"
#include "app/edge/png_codec.hpp"
#include "app/edge/png_file.hpp"
#include "app/edge/tiff_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/io/gwy.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;

namespace {
// CRC-32 of PNG chunks (ISO 3309), for editing a header in a test.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}
const std::string kData = TELENANO_SOURCE_DIR "/tests/edge/data/";
const std::string kGoldens = TELENANO_SOURCE_DIR "/tests/render/golden/";
}  // namespace

TEST(Codecs, HeightMapImagesAreTheBytesOpenCvWrote) {
  test_util::ScratchDir dir;
  const core::AfmFile scan = io::read_gwy(kData + "grating-16x8.gwy");
  for (const char* ext : {".png", ".tif"}) {
    const std::string out = dir.file(std::string("g") + ext);
    edge::write_image(scan.channels.at(0), out);
    EXPECT_EQ(test_util::read_bytes(out), test_util::read_bytes(kData + "grating-16x8.opencv" + ext)) << ext;
  }
}

// Decoding a golden picture and encoding it again gives the golden's bytes:
// same pixels and the same zlib stream (level 6, adaptive filters).
TEST(Codecs, PicturesRoundTripToTheSameBytes) {
  test_util::ScratchDir dir;
  for (const char* name : {"view2d.png", "view3d.png", "composite.png"}) {
    const core::Image img = edge::read_png(kGoldens + name);
    ASSERT_EQ(img.channels, 4);
    for (std::size_t k = 3; k < img.pixels.size(); k += 4) ASSERT_EQ(img.pixels[k], 255) << "alpha is opaque";
    edge::write_png(img, dir.file(name));
    EXPECT_EQ(test_util::read_bytes(dir.file(name)), test_util::read_bytes(kGoldens + name)) << name;
  }
}

TEST(Codecs, GreyLevelsRoundTripExactlyThroughBothFormats) {
  std::vector<std::uint16_t> levels(37 * 11);
  for (std::size_t k = 0; k < levels.size(); ++k) levels[k] = std::uint16_t(k * 2654435761u >> 16);
  const auto png = edge::encode_png(levels.data(), 37, 11, 1, 16, -1, "x.png");
  const edge::GreyRaster a = edge::decode_png_grey(png, "x.png");
  EXPECT_EQ(a.bits, 16);
  EXPECT_EQ(a.levels, levels);
  const auto tif = edge::encode_tiff_grey16(levels.data(), 37, 11, "x.tif");
  const edge::GreyRaster b = edge::decode_tiff_grey(tif, "x.tif");
  EXPECT_EQ(b.bits, 16);
  EXPECT_EQ(b.levels, levels);
}

// Colour becomes grey with the ITU-R 601 weights (as OpenCV's IMREAD_GRAYSCALE
// did): pure red 255 -> 76, green -> 150, blue -> 29; grey stays grey.
TEST(Codecs, ColourPicturesAreReadAsGrey) {
  const std::uint8_t rgb[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 77, 77, 77};
  const edge::GreyRaster g = edge::decode_png_grey(edge::encode_png(rgb, 4, 1, 3, 8, 6, "c.png"), "c.png");
  ASSERT_EQ(g.levels.size(), 4u);
  EXPECT_EQ(g.bits, 8);
  EXPECT_NEAR(g.levels[0], 76, 1);
  EXPECT_NEAR(g.levels[1], 150, 1);
  EXPECT_NEAR(g.levels[2], 29, 1);
  EXPECT_EQ(g.levels[3], 77);
}

TEST(Codecs, DamagedImagesAreFileErrorsWithTheDecodersWords) {
  const std::vector<std::uint16_t> levels(64 * 64, 1000);
  for (const bool png : {true, false}) {
    auto bytes = png ? edge::encode_png(levels.data(), 64, 64, 1, 16, -1, "d.png")
                     : edge::encode_tiff_grey16(levels.data(), 64, 64, "d.tif");
    bytes.resize(bytes.size() / 2);
    try {
      png ? (void)edge::decode_png_grey(bytes, "d.png") : (void)edge::decode_tiff_grey(bytes, "d.tif");
      ADD_FAILURE() << "half an image was accepted";
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(png ? "cannot decode the PNG" : "cannot decode the TIFF"),
                std::string::npos)
          << e.what();
    }
  }
  // A PNG header claiming 16000 x 16000 16-bit pixels (512 MB) in a few bytes is refused
  // before anything is allocated for it.
  auto bytes = edge::encode_png(levels.data(), 64, 64, 1, 16, -1, "d.png");
  for (std::size_t k : {16u, 20u}) bytes[k] = 0, bytes[k + 1] = 0, bytes[k + 2] = 0x3E, bytes[k + 3] = 0x80;
  const std::uint32_t crc = crc32(bytes.data() + 12, 17);  // "IHDR" and its 13 bytes
  for (int k = 0; k < 4; ++k) bytes[29 + std::size_t(k)] = std::uint8_t(crc >> (24 - 8 * k));
  try {
    edge::decode_png_grey(bytes, "bomb.png");
    ADD_FAILURE() << "a 16000 x 16000 claim was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be held in"), std::string::npos) << e.what();
  }
}

// A sidecar that is a FIFO would block a reader that opened it blindly.
TEST(Codecs, AFifoSidecarIsRefusedAtOnce) {
  test_util::ScratchDir dir;
  const core::AfmFile scan = io::read_gwy(kData + "grating-16x8.gwy");
  edge::write_image(scan.channels.at(0), dir.file("f.png"));
  std::filesystem::remove(dir.file("f.png.json"));
  ASSERT_EQ(::mkfifo(dir.file("f.png.json").c_str(), 0600), 0);
  try {
    edge::read_image(dir.file("f.png"));
    ADD_FAILURE() << "read through a FIFO sidecar";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("is a FIFO"), std::string::npos) << e.what();
  }
}
