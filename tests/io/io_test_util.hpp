// Helpers shared by the file-format tests (tests/io and tests/app): seeded
// test maps, a scratch folder removed at the end, byte-level file access and
// the location of the shared real sample files.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::test_util {

// A map with a smooth surface plus seeded noise, non-trivial offsets and units.
inline core::HeightMap make_map(int xres, int yres, unsigned seed = 1) {
  core::HeightMap m(xres, yres, 2.5e-6, 1.5e-6);
  m.xoff_m = -1.25e-7;
  m.yoff_m = 3.5e-7;
  m.title = "Topography (µ-test)";
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-10);
  for (int r = 0; r < yres; ++r)
    for (int c = 0; c < xres; ++c) m.at(c, r) = 5e-9 * std::sin(0.3 * c) * std::cos(0.2 * r) + noise(rng);
  return m;
}

// A folder under the system temp dir, deleted with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "telenano-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline std::string samples_dir() { return std::string(TELENANO_SHARED_DIR) + "/samples"; }
inline bool have_samples() { return std::filesystem::is_directory(samples_dir()); }

#define TELENANO_REQUIRE_SAMPLES()                                                                          \
  do {                                                                                                      \
    if (!::telenano::test_util::have_samples())                                                               \
      GTEST_SKIP() << "shared samples folder " << ::telenano::test_util::samples_dir() << " is absent";       \
  } while (0)

// Same shape, size, offsets, units and title; samples within rel_tol of the
// map's largest magnitude (0 = bit-exact).
inline void expect_same_map(const core::HeightMap& a, const core::HeightMap& b, double rel_tol,
                            bool check_title = true) {
  EXPECT_EQ(a.xres, b.xres);
  EXPECT_EQ(a.yres, b.yres);
  EXPECT_DOUBLE_EQ(a.xreal_m, b.xreal_m);
  EXPECT_DOUBLE_EQ(a.yreal_m, b.yreal_m);
  EXPECT_DOUBLE_EQ(a.xoff_m, b.xoff_m);
  EXPECT_DOUBLE_EQ(a.yoff_m, b.yoff_m);
  EXPECT_EQ(a.xy_unit, b.xy_unit);
  EXPECT_EQ(a.z_unit, b.z_unit);
  if (check_title) {
    EXPECT_EQ(a.title, b.title);
  }
  ASSERT_EQ(a.data.size(), b.data.size());
  double scale = 0;
  for (double v : a.data) scale = std::max(scale, std::fabs(v));
  std::size_t bad = 0;
  for (std::size_t k = 0; k < a.data.size(); ++k) {
    const bool ok = rel_tol == 0 ? (a.data[k] == b.data[k]) : std::fabs(a.data[k] - b.data[k]) <= rel_tol * scale;
    if (!ok && bad++ < 3) ADD_FAILURE() << "sample " << k << ": " << a.data[k] << " vs " << b.data[k];
  }
  EXPECT_EQ(bad, 0u);
}

}  // namespace telenano::test_util
