// 16-bit PNG/TIFF height maps with their sidecar JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "app/edge/image_io.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "tests/common/file_error_of.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {
void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
std::string error_of(const std::string& path, const edge::ImageOptions& options = {}) {
  return test_util::file_error_of([&] { edge::read_image(path, options); });
}
}  // namespace

TEST(ImageIo, PngAndTiffRoundTripWithinOneGreyLevel) {
  test_util::ScratchDir dir;
  const core::HeightMap m = make_map(33, 17);
  const auto st = core::stats(m);
  for (const char* name : {"m.png", "m.tif", "m.TIFF"}) {
    EXPECT_EQ(edge::write_image(m, dir.file(name)), 0u);
    ASSERT_TRUE(std::filesystem::exists(dir.file(std::string(name) + ".json"))) << name;
    const auto file = edge::read_image(dir.file(name));
    const auto& r = file.channels.at(0);
    EXPECT_EQ(file.format, std::string(name) == "m.png" ? "png" : "tiff");
    // Geometry, units and title travel exactly in the sidecar; z is quantized
    // to 65535 steps over [min, max], so half a step is the largest error.
    const double half_step = (st.max - st.min) / 65535 / 2;
    test_util::expect_same_map(m, r, (half_step * 1.001) / std::max(std::fabs(st.min), std::fabs(st.max)));
    const auto rs = core::stats(r);
    EXPECT_DOUBLE_EQ(rs.min, st.min);
    EXPECT_DOUBLE_EQ(rs.max, st.max);
  }
}

TEST(ImageIo, OptionsOverrideTheSidecar) {
  test_util::ScratchDir dir;
  edge::write_image(make_map(4, 4), dir.file("m.png"));
  edge::ImageOptions o;
  o.xreal_m = 1e-6;
  o.z_min = 0;
  o.z_max = 65535e-12;  // one grey level = 1 pm
  o.z_unit = "m";
  const auto r = edge::read_image(dir.file("m.png"), o).channels.at(0);
  EXPECT_DOUBLE_EQ(r.xreal_m, 1e-6);
  EXPECT_DOUBLE_EQ(r.yreal_m, 1e-6);  // Y follows X when only X is given
  const auto st = core::stats(r);
  EXPECT_DOUBLE_EQ(st.min, 0.0);
  EXPECT_NEAR(st.max, 65535e-12, 1e-15);
}

TEST(ImageIo, WithoutSidecarOrOptionsTheSizeIsAskedFor) {
  test_util::ScratchDir dir;
  edge::write_image(make_map(4, 4), dir.file("m.png"));
  std::filesystem::remove(dir.file("m.png.json"));
  EXPECT_NE(error_of(dir.file("m.png")).find("give --size-m X[,Y] or a sidecar"), std::string::npos);
  edge::ImageOptions size_only;
  size_only.xreal_m = 1e-6;
  EXPECT_NE(error_of(dir.file("m.png"), size_only).find("give --z-range MIN,MAX"), std::string::npos);
}

TEST(ImageIo, BadSidecarsAreFileErrorsNamingTheSidecar) {
  test_util::ScratchDir dir;
  edge::write_image(make_map(4, 3), dir.file("m.png"));
  const std::string side = dir.file("m.png.json");
  write_text(side, "{\"xreal_m\": 1e-6, \"yreal_m\": 1e-6, \"z_min\": 0, \"z_max\": 1, \"colour\": 3}");
  EXPECT_NE(error_of(dir.file("m.png")).find(side + ": unknown sidecar key 'colour'"), std::string::npos);
  write_text(side, "{\"xreal_m\": \"big\"}");
  EXPECT_NE(error_of(dir.file("m.png")).find("'xreal_m' must be a finite number"), std::string::npos);
  write_text(side, "{\"xres\": 5, \"xreal_m\": 1, \"yreal_m\": 1, \"z_min\": 0, \"z_max\": 1}");
  EXPECT_NE(error_of(dir.file("m.png")).find("sidecar says 5x3 pixels, the image has 4x3"), std::string::npos);
  write_text(side, "{\"xreal_m\": 1,");
  EXPECT_NE(error_of(dir.file("m.png")).find(side), std::string::npos);
  write_text(side, "{\"xreal_m\": -1, \"yreal_m\": 1, \"z_min\": 0, \"z_max\": 1}");
  EXPECT_NE(error_of(dir.file("m.png")).find("must be positive"), std::string::npos);
}

TEST(ImageIo, NonFiniteSamplesAreCountedAndWrittenAsGreyZero) {
  test_util::ScratchDir dir;
  core::HeightMap m = make_map(3, 3);
  m.data[4] = std::nan("");
  EXPECT_EQ(edge::write_image(m, dir.file("n.png")), 1u);
  EXPECT_DOUBLE_EQ(edge::read_image(dir.file("n.png")).channels[0].data[4], core::stats(m).min);
}

TEST(ImageIo, CorruptImagesAreFileErrors) {
  test_util::ScratchDir dir;
  for (const char* name : {"c.png", "c.tif"}) {
    edge::write_image(make_map(16, 16), dir.file(name));
    const auto bytes = test_util::read_bytes(dir.file(name));
    std::mt19937 rng(3);
    for (int trial = 0; trial < 60; ++trial) {
      auto mutant = bytes;
      if (trial % 2)
        mutant.resize(rng() % mutant.size());
      else
        for (int n = 0; n < 4; ++n) mutant[rng() % mutant.size()] = std::uint8_t(rng());
      test_util::write_bytes(dir.file(name), mutant);
      try {
        edge::read_image(dir.file(name));
      } catch (const FileError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " trial " << trial << ": not a FileError: " << e.what();
      }
    }
  }
  test_util::write_bytes(dir.file("empty.png"), {});
  EXPECT_NE(error_of(dir.file("empty.png")).find("empty file"), std::string::npos);
}
