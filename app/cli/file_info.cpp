#include "app/cli/file_info.hpp"

#include <ostream>

#include "physics/core/height_map_ops.hpp"

namespace telenano::app {

json::Value channel_info_json(const core::HeightMap& map, std::size_t index) {
  const core::HeightStats st = core::stats(map);
  const bool any = st.non_finite < map.data.size();
  json::Value c;
  c["index"] = index;
  c["title"] = map.title;
  c["xres"] = map.xres;
  c["yres"] = map.yres;
  c["xreal_m"] = map.xreal_m;
  c["yreal_m"] = map.yreal_m;
  c["xoff_m"] = map.xoff_m;
  c["yoff_m"] = map.yoff_m;
  c["z_unit"] = map.z_unit;
  c["z_min"] = any ? json::Value(st.min) : json::Value(nullptr);
  c["z_max"] = any ? json::Value(st.max) : json::Value(nullptr);
  c["z_mean"] = any ? json::Value(st.mean) : json::Value(nullptr);
  c["z_rms"] = any ? json::Value(st.rms) : json::Value(nullptr);
  return c;
}

json::Value file_info_json(const core::AfmFile& file, const std::string& shown_path) {
  json::Value out;
  out["file"] = shown_path;
  out["format"] = file.format;
  json::Array channels;
  for (std::size_t k = 0; k < file.channels.size(); ++k) channels.push_back(channel_info_json(file.channels[k], k));
  out["channels"] = std::move(channels);
  return out;
}

void print_file_warnings(std::ostream& err, const std::string& command, const core::AfmFile& file) {
  for (const auto& w : file.warnings) err << "telenano " << command << ": warning: " << file.path << ": " << w << "\n";
}

}  // namespace telenano::app
