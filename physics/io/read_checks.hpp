// Checks every reader applies to what a file declares, before it allocates
// or trusts it: positive, bounded dimensions (at most 2^28 samples), finite
// positive physical sizes, finite offsets. Failures are FileErrors at the
// byte offset of the offending field.
#pragma once

#include <cstddef>
#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::io {

// xres, yres >= 1 and xres*yres <= core::kMaxSamples.
void check_shape(const std::string& path, std::size_t offset, long long xres, long long yres);
// xreal, yreal finite and > 0; xoff, yoff finite.
void check_extent(const std::string& path, std::size_t offset, double xreal, double yreal, double xoff,
                  double yoff);

// Count NaN/Inf samples; index of the first in *first (when any).
std::size_t count_non_finite(const core::HeightMap& map, std::size_t* first);
// Append "channel I 'title': N NaN/Inf samples, the first at byte B" to file.warnings.
void warn_non_finite(core::AfmFile& file, std::size_t channel_index, std::size_t count,
                     std::size_t first_byte_offset);
// The two above for binary layouts: sample k sits at data_offset + k*bytes_per_sample.
void report_non_finite(core::AfmFile& file, std::size_t channel_index, std::size_t data_offset,
                       std::size_t bytes_per_sample);

}  // namespace telenano::io
