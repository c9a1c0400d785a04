// Plain-text matrices in the form of Gwyddion's ASCII export: '#' header
// lines, then one text row of whitespace-separated numbers per image row.
//
//   # Channel: Topography
//   # Width: 80.000 µm                  (number and unit; any SI prefix)
//   # Height: 80.000 µm
//   # Value units: m                    (prefix allowed: values are scaled)
//   # X offset: 0 m                     (telenano's addition; optional)
//   # Y offset: 0 m
//   1.0e-9	2.0e-9	...
//
// Width and Height are required (a bare matrix has no physical size); other
// "# Key: value" lines become metadata. The writer uses the shortest text that
// reads back to the same double, so the format round-trips exactly.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::io {

core::AfmFile read_text_matrix(const std::string& path);
core::AfmFile read_text_matrix_bytes(std::span<const std::uint8_t> bytes, const std::string& path);

void write_text_matrix(const core::HeightMap& map, const std::string& path);
std::string text_matrix_string(const core::HeightMap& map);

}  // namespace telenano::io
