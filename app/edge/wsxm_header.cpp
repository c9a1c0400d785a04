#include "app/edge/wsxm_header.hpp"

#include <cmath>

#include "physics/core/file_read.hpp"
#include "physics/core/json.hpp"
#include "physics/io/si_unit.hpp"
#include "physics/io/text_parse.hpp"

namespace telenano::edge {

namespace {
constexpr std::size_t kMaxHeaderBytes = 1 << 16;  // WSxM headers are a few kB
// Gwyddion's size and the header's agree to float precision when both read
// the same number; 1e-6 relative leaves room for "2 µm" printed rounded.
constexpr double kSameTolerance = 1e-6;
}  // namespace

std::optional<WsxmLength> wsxm_length(std::string_view header, std::string_view key) {
  for (std::size_t pos = 0; pos < header.size();) {
    std::size_t eol = header.find('\n', pos);
    if (eol == std::string_view::npos) eol = header.size();
    std::string_view line = io::trim(header.substr(pos, eol - pos));
    pos = eol + 1;
    if (line.substr(0, key.size()) != key || line.substr(key.size(), 1) != ":") continue;
    const std::string_view value = io::trim(line.substr(key.size() + 1));
    // "2 µm": a number, blanks, a unit.
    const std::size_t blank = value.find(' ');
    if (blank == std::string_view::npos) return std::nullopt;
    const auto number = io::parse_number(value.substr(0, blank));
    const std::string_view unit = io::trim(value.substr(blank));
    const io::SiUnit si = io::parse_si_unit(io::to_valid_utf8(unit));
    if (!number || si.base != "m") return std::nullopt;
    WsxmLength out;
    out.value_m = *number * io::pow10_int(si.power10);
    out.latin1_micro = !unit.empty() && static_cast<unsigned char>(unit[0]) == 0xB5;
    return out;
  }
  return std::nullopt;
}

void correct_wsxm_latin1_micro(core::AfmFile& file, const std::string& path) {
  std::string header;
  try {
    const std::vector<std::uint8_t> head = core::read_file_head(path, kMaxHeaderBytes);
    header.assign(head.begin(), head.end());
  } catch (const std::exception&) {
    return;  // the import itself read it; nothing to compare with
  }
  if (const std::size_t end = header.find("[Header end]"); end != std::string::npos) header.resize(end);
  const auto x = wsxm_length(header, "X Amplitude");
  const auto y = wsxm_length(header, "Y Amplitude");
  if (!x || !y) return;
  for (std::size_t k = 0; k < file.channels.size(); ++k) {
    core::HeightMap& map = file.channels[k];
    auto same = [](double a, double b) { return std::abs(a - b) <= kSameTolerance * std::abs(b); };
    if (same(map.xreal_m, x->value_m) && same(map.yreal_m, y->value_m)) continue;
    const bool thousandth = same(map.xreal_m * 1000, x->value_m) && same(map.yreal_m * 1000, y->value_m);
    if (thousandth && (x->latin1_micro || y->latin1_micro)) {
      map.xreal_m *= 1000, map.yreal_m *= 1000;  // the sizes; the offsets come from "X Offset" in nm
      file.warnings.push_back("channel " + std::to_string(k) + " '" + map.title +
                              "': the header's sizes are in Latin-1 µm, which Gwyddion reads 1000 times too small; "
                              "corrected to " + json::format_number(map.xreal_m) + " m x " +
                              json::format_number(map.yreal_m) + " m as the header says");
    } else {
      file.warnings.push_back("channel " + std::to_string(k) + " '" + map.title + "': Gwyddion's size " +
                              json::format_number(map.xreal_m) + " m x " + json::format_number(map.yreal_m) +
                              " m differs from the header's X/Y Amplitude " + json::format_number(x->value_m) +
                              " m x " + json::format_number(y->value_m) + " m");
    }
  }
}

}  // namespace telenano::edge
