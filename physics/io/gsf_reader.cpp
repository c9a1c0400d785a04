// Reader for Gwyddion Simple Field files (layout in gsf.hpp).
#include <cstring>

#include "physics/core/error.hpp"
#include "physics/io/byte_cursor.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/read_checks.hpp"
#include "physics/io/si_unit.hpp"
#include "physics/io/text_parse.hpp"

namespace telenano::io {

namespace {
constexpr std::string_view kMagic = "Gwyddion Simple Field 1.0\n";

struct HeaderLine {
  std::string_view name, value;
  std::size_t offset;  // of the line start
};
}  // namespace

core::AfmFile read_gsf_bytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (text.substr(0, kMagic.size()) != kMagic)
    throw FileError(path, 0, "not a Gwyddion Simple Field file (first line is not 'Gwyddion Simple Field 1.0')");
  const std::size_t nul = text.find('\0', kMagic.size());
  if (nul == std::string_view::npos)
    throw FileError(path, bytes.size(), "file ends inside the header (no NUL terminator)");

  // Header lines "name = value".
  std::vector<HeaderLine> lines;
  for (std::size_t pos = kMagic.size(); pos < nul;) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos || eol > nul) eol = nul;
    const std::string_view line = text.substr(pos, eol - pos);
    if (!trim(line).empty()) {
      const std::size_t eq = line.find('=');
      if (eq == std::string_view::npos) throw FileError(path, pos, "header line has no '=': not 'name = value'");
      const std::string_view name = trim(line.substr(0, eq));
      if (name.empty()) throw FileError(path, pos, "header line has an empty name");
      lines.push_back({name, trim(line.substr(eq + 1)), pos});
    }
    pos = eol + 1;
  }
  auto find = [&](std::string_view name) -> const HeaderLine* {
    const HeaderLine* found = nullptr;
    for (const auto& l : lines)
      if (l.name == name) found = &l;  // the last one wins
    return found;
  };
  auto integer = [&](std::string_view name) {
    const HeaderLine* l = find(name);
    if (!l) throw FileError(path, nul, "header lacks the mandatory " + std::string(name));
    const auto v = parse_whole_integer(l->value);
    if (!v) throw FileError(path, l->offset, std::string(name) + " '" + to_valid_utf8(l->value) + "' is not an integer");
    return std::pair{*v, l->offset};
  };
  auto number = [&](std::string_view name, double fallback) {
    const HeaderLine* l = find(name);
    if (!l) return fallback;
    const auto v = parse_number(l->value);
    if (!v) throw FileError(path, l->offset, std::string(name) + " '" + to_valid_utf8(l->value) + "' is not a number");
    return *v;
  };
  const auto [xres, xres_at] = integer("XRes");
  const auto [yres, yres_at] = integer("YRes");
  check_shape(path, xres_at < yres_at ? xres_at : yres_at, xres, yres);

  core::HeightMap map;
  map.xres = int(xres);
  map.yres = int(yres);
  const SiUnit xy = parse_si_unit(find("XYUnits") ? find("XYUnits")->value : "");
  const SiUnit z = parse_si_unit(find("ZUnits") ? find("ZUnits")->value : "");
  const double xy_scale = pow10_int(xy.power10);
  map.xreal_m = number("XReal", 1.0) * xy_scale;
  map.yreal_m = number("YReal", 1.0) * xy_scale;
  map.xoff_m = number("XOffset", 0.0) * xy_scale;
  map.yoff_m = number("YOffset", 0.0) * xy_scale;
  map.xy_unit = xy.base;
  map.z_unit = z.base;
  check_extent(path, kMagic.size(), map.xreal_m, map.yreal_m, map.xoff_m, map.yoff_m);
  if (const HeaderLine* t = find("Title")) map.title = to_valid_utf8(t->value);
  static constexpr std::string_view kKnown[] = {"XRes",    "YRes",    "XReal",   "YReal", "XOffset",
                                                "YOffset", "XYUnits", "ZUnits", "Title"};
  for (const auto& l : lines) {
    bool known = false;
    for (auto k : kKnown) known = known || l.name == k;
    if (!known) map.metadata[to_valid_utf8(l.name)] = to_valid_utf8(l.value);
  }

  // 1-4 NUL bytes align the data to a multiple of 4.
  const std::size_t data_at = (nul / 4 + 1) * 4;
  for (std::size_t k = nul; k < data_at; ++k)
    if (k >= bytes.size() || bytes[k] != 0)
      throw FileError(path, k, k >= bytes.size() ? "file ends inside the header padding" : "header padding byte is not NUL");
  const std::size_t count = std::size_t(xres) * std::size_t(yres);
  if ((bytes.size() - data_at) / 4 < count)
    throw FileError(path, bytes.size(),
                    "file ends inside the data: " + std::to_string(xres) + "x" + std::to_string(yres) +
                        " float32 samples need " + std::to_string(count * 4) + " bytes, " +
                        std::to_string(bytes.size() - data_at) + " are there");
  // The format fixes the file's length (Gwyddion refuses any other too): bytes
  // past the data mean the header and the data are not from one write.
  if (bytes.size() - data_at != count * 4)
    throw FileError(path, data_at + count * 4,
                    std::to_string(bytes.size() - data_at - count * 4) + " bytes follow the " + std::to_string(xres) +
                        "x" + std::to_string(yres) +
                        " samples the header announces: the header and the data do not belong together "
                        "(two writers at once, or a damaged file)");
  reserve_samples(map.data, count);
  const double z_scale = pow10_int(z.power10);
  const std::uint8_t* p = bytes.data() + data_at;
  for (std::size_t k = 0; k < count; ++k) map.data.push_back(double(load_f32le(p + 4 * k)) * z_scale);

  core::AfmFile file;
  file.path = path;
  file.format = "gsf";
  file.channels.push_back(std::move(map));
  report_non_finite(file, 0, data_at, 4);
  return file;
}

core::AfmFile read_gsf(const std::string& path) {
  const FileBytes file(path);
  return read_gsf_bytes(file.bytes(), path);
}

}  // namespace telenano::io
