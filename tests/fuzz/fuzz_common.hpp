// Shared by the fuzz targets: what counts as a finding. A reader may reject
// its input only with telenano::FileError; anything else escaping (another
// exception, a sanitizer report, a crash, a hang) is a bug. What it accepts
// must be a valid map that the matching writer can write and the reader read
// back to the same values.
#pragma once

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <optional>

#include "physics/core/error.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::fuzz {

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what);
  std::abort();
}

// What `read()` accepted, or nullopt when it refused the input with
// telenano::FileError, the one refusal allowed (anything else escapes to
// libFuzzer, which reports it).
template <class Read>
auto accepted(Read read) -> std::optional<decltype(read())> {
  try {
    return read();
  } catch (const FileError&) {
    return std::nullopt;
  }
}

inline bool same_value(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// Every accepted channel passes HeightMap::validate (throws otherwise).
inline void check_valid(const core::AfmFile& file) {
  if (file.channels.empty()) finding("reader returned a file without channels");
  for (const auto& map : file.channels) map.validate();
}

inline void check_same(const core::HeightMap& a, const core::HeightMap& b) {
  if (a.xres != b.xres || a.yres != b.yres || a.data.size() != b.data.size()) finding("round trip changed the shape");
  if (a.xreal_m != b.xreal_m || a.yreal_m != b.yreal_m || a.xoff_m != b.xoff_m || a.yoff_m != b.yoff_m)
    finding("round trip changed the physical size or offsets");
  if (a.z_unit != b.z_unit || a.xy_unit != b.xy_unit) finding("round trip changed the units");
  for (std::size_t k = 0; k < a.data.size(); ++k)
    if (!same_value(a.data[k], b.data[k])) finding("round trip changed a sample");
}

}  // namespace telenano::fuzz
