// Gwyddion Simple Field files (.gsf): a text header, NUL padding, then
// little-endian float32 samples, row by row.
//
//   Gwyddion Simple Field 1.0\n        (exactly this first line)
//   XRes = 300\n  YRes = 300\n          (required)
//   XReal = 8e-05\n YReal = 8e-05\n     (optional, default 1)
//   XOffset, YOffset, XYUnits, ZUnits, Title, and any other "Key = Value" lines
//   1 to 4 NUL bytes so that the header length is a multiple of 4
//   XRes*YRes float32 samples
//
// The specification asks for base units; when a file has a prefixed unit
// ("nm") we scale the numbers to the base unit (Gwyddion 2.62 ignores the
// prefix instead). Other keys become metadata.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::io {

core::AfmFile read_gsf(const std::string& path);
core::AfmFile read_gsf_bytes(std::span<const std::uint8_t> bytes, const std::string& path);

// One channel; samples are stored as float32 (about 7 significant digits).
void write_gsf(const core::HeightMap& map, const std::string& path);
std::vector<std::uint8_t> gsf_bytes(const core::HeightMap& map);

}  // namespace telenano::io
