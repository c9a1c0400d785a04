// Writer for plain-text matrices (layout in text_matrix.hpp).
#include <charconv>

#include "physics/core/json.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/si_unit.hpp"
#include "physics/io/text_matrix.hpp"
#include "physics/io/text_parse.hpp"

namespace telenano::io {

namespace {
// Shortest text that reads back to the same double ("nan", "inf" included).
void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
}  // namespace

std::string text_matrix_string(const core::HeightMap& map) {
  map.validate();
  std::string out;
  out.reserve(map.data.size() * 14 + 256);
  const std::string xy = one_line(map.xy_unit);
  out += "# Channel: " + one_line(map.title) + "\n";
  out += "# Width: " + json::format_number(map.xreal_m) + " " + xy + "\n";
  out += "# Height: " + json::format_number(map.yreal_m) + " " + xy + "\n";
  out += "# Value units: " + one_line(map.z_unit) + "\n";
  out += "# X offset: " + json::format_number(map.xoff_m) + " " + xy + "\n";
  out += "# Y offset: " + json::format_number(map.yoff_m) + " " + xy + "\n";
  for (const auto& [key, value] : map.metadata) {
    std::string k(trim(one_line(key)));
    for (char& ch : k)
      if (ch == ':') ch = '_';
    static constexpr std::string_view kReserved[] = {"Channel", "Width", "Height", "Value units", "X offset",
                                                     "Y offset"};
    bool reserved = k.empty();
    for (auto r : kReserved) reserved = reserved || k == r;
    if (reserved) continue;
    out += "# " + k + ": " + one_line(value) + "\n";
  }
  for (int r = 0; r < map.yres; ++r) {
    for (int c = 0; c < map.xres; ++c) {
      if (c) out += '\t';
      append_number(out, map.at(c, r));
    }
    out += '\n';
  }
  return out;
}

void write_text_matrix(const core::HeightMap& map, const std::string& path) {
  const std::string text = text_matrix_string(map);
  write_file_bytes(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

}  // namespace telenano::io
