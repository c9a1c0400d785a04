#include "app/cli/file_info.hpp"

#include <charconv>
#include <ostream>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/utf8.hpp"

namespace telenano::app {

long channel_id_of(const core::HeightMap& map, std::size_t index) {
  return map.channel_id >= 0 ? map.channel_id : long(index);
}

json::Value channel_info_json(const core::HeightMap& map, std::size_t index) {
  const core::HeightStats st = core::stats(map);
  const bool any = st.non_finite < map.data.size();
  json::Value c;
  c["index"] = index;
  c["id"] = channel_id_of(map, index);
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

std::size_t pick_channel(const core::AfmFile& file, const std::string& spec, const std::string& option) {
  const bool by_id = spec.rfind("id:", 0) == 0;
  const std::string digits = by_id ? spec.substr(3) : spec;
  long n = -1;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() || n < 0)
    throw InputError(option + ": '" + spec + "' is not N (an index) or id:K (the file's channel number)");
  std::string have;
  for (std::size_t k = 0; k < file.channels.size(); ++k) {
    const long id = channel_id_of(file.channels[k], k);
    if (by_id ? id == n : long(k) == n) return k;
    have += (have.empty() ? "" : ", ") + std::to_string(k) + (id == long(k) ? "" : " (id:" + std::to_string(id) + ")");
  }
  throw InputError(option + " " + spec + ": " + file.path + " has " + std::to_string(file.channels.size()) + " channel" +
                   (file.channels.size() == 1 ? "" : "s") + ": " + (have.empty() ? "none" : have));
}

void print_file_warnings(std::ostream& err, const std::string& command, const core::AfmFile& file) {
  for (const auto& w : file.warnings)
    err << "telenano " << command << ": warning: " << core::printable(file.path) << ": " << core::printable(w) << "\n";
}

}  // namespace telenano::app
