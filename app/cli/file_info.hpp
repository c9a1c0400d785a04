// The JSON that `telenano info` prints for a loaded file (a CLI contract):
// {"file", "format", "channels": [{"index", "id", "title", "xres", "yres",
// "xreal_m", "yreal_m", "xoff_m", "yoff_m", "z_unit", "z_min", "z_max",
// "z_mean", "z_rms"}]}, z values in the channel's unit, NaN/Inf samples left
// out of them. "index" counts telenano's channels 0, 1, ...; "id" is the
// file's own channel number (a .gwy's /N/data, which may start at 1 or 3),
// the index for formats that have none.
#pragma once

#include <iosfwd>
#include <string>

#include "physics/core/height_map.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

json::Value channel_info_json(const core::HeightMap& map, std::size_t index);
json::Value file_info_json(const core::AfmFile& file, const std::string& shown_path);

// The file's number for channel `index` ("id" above).
long channel_id_of(const core::HeightMap& map, std::size_t index);

// --channel's value: "N", an index as telenano info lists them, or "id:K",
// the file's own channel number ("id"). The index; telenano::InputError
// naming what the file has otherwise. kChannelHelp says it for --help.
std::size_t pick_channel(const core::AfmFile& file, const std::string& spec, const std::string& option = "--channel");
inline constexpr const char* kChannelHelp =
    "N, its index (0, 1, ... as telenano info lists them), or id:K, the file's\n"
    "      own channel number (\"id\" in telenano info)";

// "telenano CMD: warning: FILE: ..." for each reader warning, printable.
void print_file_warnings(std::ostream& err, const std::string& command, const core::AfmFile& file);

}  // namespace telenano::app
