// Reader for plain-text matrices (layout in text_matrix.hpp). One pass over
// the bytes: header lines, then rows of numbers; every error names the byte
// offset of the line or number at fault.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "physics/core/error.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/read_checks.hpp"
#include "physics/io/si_unit.hpp"
#include "physics/io/text_matrix.hpp"
#include "physics/io/text_parse.hpp"

namespace telenano::io {

namespace {

struct Length {
  double value = 0;
  SiUnit unit;
  bool present = false;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// "80.000 µm" -> 80 and {m, -6}.
Length parse_length(std::string_view text, const std::string& path, std::size_t offset, std::string_view key) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  Length len;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), len.value);
  if (text.empty() || ec != std::errc())
    throw FileError(path, offset, "'# " + std::string(key) + ":' value '" + to_valid_utf8(text) + "' is not a number");
  len.unit = parse_si_unit(std::string_view(ptr, std::size_t(text.data() + text.size() - ptr)));
  len.present = true;
  return len;
}

}  // namespace

core::AfmFile read_text_matrix_bytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw FileError(path, nul, "NUL byte: this is not a text file");

  core::HeightMap map;
  Length width, height, xoff, yoff;
  SiUnit value_unit;
  bool has_value_unit = false;
  std::size_t first_bad = 0, bad_count = 0;
  long long columns = -1;  // of the first data row
  long long rows = 0;

  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    const std::size_t line_at = pos;
    pos = eol + 1;
    std::size_t lead = 0;
    while (lead < line.size() && is_blank(line[lead])) ++lead;
    if (lead == line.size()) continue;  // blank line
    if (line[lead] == '#') {
      // "# Key: value" header (or comment) lines.
      const std::string_view body = trim(line.substr(lead + 1));
      const std::size_t colon = body.find(':');
      if (colon == std::string_view::npos) continue;
      // Keys and values as valid single-line UTF-8, trimmed.
      const std::string key_text = one_line(to_valid_utf8(body.substr(0, colon)));
      const std::string value_text = one_line(to_valid_utf8(body.substr(colon + 1)));
      const std::string_view key = trim(key_text);
      const std::string_view value = trim(value_text);
      if (key == "Channel") {
        map.title = std::string(value);
      } else if (key == "Width") {
        width = parse_length(value, path, line_at, key);
      } else if (key == "Height") {
        height = parse_length(value, path, line_at, key);
      } else if (key == "X offset") {
        xoff = parse_length(value, path, line_at, key);
      } else if (key == "Y offset") {
        yoff = parse_length(value, path, line_at, key);
      } else if (key == "Value units") {
        value_unit = parse_si_unit(value);
        has_value_unit = true;
      } else if (!key.empty() && rows == 0) {
        map.metadata[std::string(key)] = std::string(value);
      }
      continue;
    }
    // A data row.
    long long count = 0;
    for (std::size_t k = lead; k < line.size();) {
      std::size_t end = k;
      while (end < line.size() && !is_blank(line[end])) ++end;
      const char* first = line.data() + k;
      const char* last = line.data() + end;
      if (*first == '+') ++first;
      double v = 0;
      const auto [ptr, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || ptr != last) {
        if (ec == std::errc::result_out_of_range && ptr == last)
          throw FileError(path, line_at + k, "number '" + to_valid_utf8(line.substr(k, end - k)) + "' is out of range");
        throw FileError(path, line_at + k, "'" + to_valid_utf8(line.substr(k, std::min<std::size_t>(end - k, 40))) +
                                               "' is not a number");
      }
      if (map.data.size() >= core::kMaxSamples)
        throw FileError(path, line_at + k, "more than 2^28 samples");
      if (!std::isfinite(v) && bad_count++ == 0) first_bad = line_at + k;
      map.data.push_back(v);
      ++count;
      k = end;
      while (k < line.size() && is_blank(line[k])) ++k;
    }
    if (columns < 0) columns = count;
    if (count != columns)
      throw FileError(path, line_at, "row " + std::to_string(rows) + " has " + std::to_string(count) +
                                         " values, the first row has " + std::to_string(columns));
    ++rows;
  }

  if (rows == 0) throw FileError(path, bytes.size(), "no data rows");
  check_shape(path, 0, columns, rows);
  if (!width.present || !height.present)
    throw FileError(path, 0, std::string("no '# ") + (width.present ? "Height" : "Width") +
                                 ":' header line: the physical size is unknown");
  if (width.unit.base != height.unit.base)
    throw FileError(path, 0, "Width and Height have different units");
  map.xres = int(columns);
  map.yres = int(rows);
  map.xy_unit = width.unit.base;
  map.xreal_m = width.value * pow10_int(width.unit.power10);
  map.yreal_m = height.value * pow10_int(height.unit.power10);
  if (xoff.present) map.xoff_m = xoff.value * pow10_int(xoff.unit.power10);
  if (yoff.present) map.yoff_m = yoff.value * pow10_int(yoff.unit.power10);
  check_extent(path, 0, map.xreal_m, map.yreal_m, map.xoff_m, map.yoff_m);
  map.z_unit = has_value_unit ? value_unit.base : "";
  if (value_unit.power10 != 0) {
    const double scale = pow10_int(value_unit.power10);
    for (double& v : map.data) v *= scale;
  }

  core::AfmFile file;
  file.path = path;
  file.format = "txt";
  file.channels.push_back(std::move(map));
  if (bad_count > 0) warn_non_finite(file, 0, bad_count, first_bad);
  return file;
}

core::AfmFile read_text_matrix(const std::string& path) {
  const FileBytes file(path);
  return read_text_matrix_bytes(file.bytes(), path);
}

}  // namespace telenano::io
