#include "physics/io/read_checks.hpp"

#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::io {

void check_shape(const std::string& path, std::size_t offset, long long xres, long long yres) {
  if (xres < 1 || yres < 1)
    throw FileError(path, offset,
                    "resolution " + std::to_string(xres) + "x" + std::to_string(yres) + " is not positive");
  // Both are < 2^63; compare without overflow.
  if (std::uint64_t(xres) > core::kMaxSamples || std::uint64_t(yres) > core::kMaxSamples / std::uint64_t(xres))
    throw FileError(path, offset,
                    "resolution " + std::to_string(xres) + "x" + std::to_string(yres) +
                        " exceeds the limit of 2^28 samples");
}

void check_extent(const std::string& path, std::size_t offset, double xreal, double yreal, double xoff,
                  double yoff) {
  if (!(std::isfinite(xreal) && xreal > 0 && std::isfinite(yreal) && yreal > 0))
    throw FileError(path, offset,
                    "physical size " + json::format_number(xreal) + " x " + json::format_number(yreal) +
                        " is not positive and finite");
  if (!(std::isfinite(xoff) && std::isfinite(yoff)))
    throw FileError(path, offset, "offsets are not finite");
}

std::size_t count_non_finite(const core::HeightMap& map, std::size_t* first) {
  std::size_t count = 0;
  for (std::size_t k = 0; k < map.data.size(); ++k) {
    if (!std::isfinite(map.data[k])) {
      if (count == 0 && first) *first = k;
      ++count;
    }
  }
  return count;
}

void warn_non_finite(core::AfmFile& file, std::size_t channel_index, std::size_t count,
                     std::size_t first_byte_offset) {
  const auto& map = file.channels.at(channel_index);
  file.warnings.push_back("channel " + std::to_string(channel_index) + " '" + map.title + "': " +
                          std::to_string(count) + " NaN/Inf sample" + (count == 1 ? "" : "s") +
                          ", the first at byte " + std::to_string(first_byte_offset));
}

void report_non_finite(core::AfmFile& file, std::size_t channel_index, std::size_t data_offset,
                       std::size_t bytes_per_sample) {
  std::size_t first = 0;
  const std::size_t count = count_non_finite(file.channels.at(channel_index), &first);
  if (count > 0) warn_non_finite(file, channel_index, count, data_offset + first * bytes_per_sample);
}

}  // namespace telenano::io
