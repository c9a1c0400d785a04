// The JSON that `telenano info` prints for a loaded file (a CLI contract):
// {"file", "format", "channels": [{"index", "title", "xres", "yres", "xreal_m",
// "yreal_m", "xoff_m", "yoff_m", "z_unit", "z_min", "z_max", "z_mean",
// "z_rms"}]}, z values in the channel's unit, NaN/Inf samples left out of them.
#pragma once

#include <iosfwd>
#include <string>

#include "physics/core/height_map.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

json::Value channel_info_json(const core::HeightMap& map, std::size_t index);
json::Value file_info_json(const core::AfmFile& file, const std::string& shown_path);

// "telenano CMD: warning: FILE: ..." for each reader warning.
void print_file_warnings(std::ostream& err, const std::string& command, const core::AfmFile& file);

}  // namespace telenano::app
