// Writer for Gwyddion Simple Field files (layout in gsf.hpp).
#include <string>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "physics/io/byte_writer.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/si_unit.hpp"
#include "physics/io/text_parse.hpp"

namespace telenano::io {

namespace {
// Metadata names become identifiers, as the specification asks of field names.
std::string identifier(std::string_view name) {
  std::string out;
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
    out += ok ? ch : '_';
  }
  if (!out.empty() && out[0] >= '0' && out[0] <= '9') out.insert(out.begin(), '_');
  return out;
}
}  // namespace

std::vector<std::uint8_t> gsf_bytes(const core::HeightMap& map) {
  map.validate();
  std::string header = "Gwyddion Simple Field 1.0\n";
  auto line = [&](std::string_view name, std::string_view value) {
    header += std::string(name) + " = " + std::string(trim(one_line(value))) + "\n";
  };
  line("XRes", std::to_string(map.xres));
  line("YRes", std::to_string(map.yres));
  line("XReal", json::format_number(map.xreal_m));
  line("YReal", json::format_number(map.yreal_m));
  line("XOffset", json::format_number(map.xoff_m));
  line("YOffset", json::format_number(map.yoff_m));
  line("XYUnits", map.xy_unit);
  line("ZUnits", map.z_unit);
  if (!map.title.empty()) line("Title", map.title);
  static constexpr std::string_view kReserved[] = {"XRes",    "YRes",    "XReal",   "YReal", "XOffset",
                                                   "YOffset", "XYUnits", "ZUnits", "Title"};
  for (const auto& [name, value] : map.metadata) {
    const std::string key = identifier(name);
    bool reserved = key.empty();
    for (auto r : kReserved) reserved = reserved || key == r;
    if (!reserved) line(key, value);
  }
  header.append(4 - header.size() % 4, '\0');  // 1 to 4 NULs to a multiple of 4

  ByteWriter w;
  w.reserve(header.size() + map.data.size() * 4);
  w.raw(header);
  w.f32_array(map.data);
  return std::move(w.bytes());
}

void write_gsf(const core::HeightMap& map, const std::string& path) { write_file_bytes(path, gsf_bytes(map)); }

}  // namespace telenano::io
