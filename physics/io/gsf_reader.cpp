// Reader for Gwyddion Simple Field files (layout in gsf.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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

// The header's NUL, searched from `from`; npos when `head` has none.
std::size_t find_nul(std::span<const std::uint8_t> head, std::size_t from) {
  if (from >= head.size()) return std::string_view::npos;
  const void* at = std::memchr(head.data() + from, 0, head.size() - from);
  return at ? std::size_t(static_cast<const std::uint8_t*>(at) - head.data()) : std::string_view::npos;
}

// What the header says: the map without its samples, where they start, how
// many, and the factor to the z unit's base.
struct GsfLayout {
  core::HeightMap map;
  std::size_t data_at = 0, count = 0;
  double z_scale = 1;
  std::size_t non_finite = 0, first_non_finite = 0;  // NaN/Inf samples, counted while decoded
};

// Parses the header in `head`, the first bytes of a file of `file_size`
// bytes: the whole file, or at least up to 4 bytes past the header's NUL.
// Every refusal of the format is here, the file's length against the
// announced samples included.
GsfLayout parse_header(std::span<const std::uint8_t> head, std::uint64_t file_size, const std::string& path) {
  const std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
  if (text.substr(0, kMagic.size()) != kMagic)
    throw FileError(path, 0, "not a Gwyddion Simple Field file (first line is not 'Gwyddion Simple Field 1.0')");
  const std::size_t nul = find_nul(head, kMagic.size());
  if (nul == std::string_view::npos)
    throw FileError(path, std::size_t(file_size), "file ends inside the header (no NUL terminator)");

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

  GsfLayout layout;
  core::HeightMap& map = layout.map;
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
    if (k >= file_size || head[k] != 0)
      throw FileError(path, k, k >= file_size ? "file ends inside the header padding" : "header padding byte is not NUL");
  const std::size_t count = std::size_t(xres) * std::size_t(yres);
  const std::uint64_t data_bytes = file_size - data_at;
  if (data_bytes / 4 < count)
    throw FileError(path, std::size_t(file_size),
                    "file ends inside the data: " + std::to_string(xres) + "x" + std::to_string(yres) +
                        " float32 samples need " + std::to_string(count * 4) + " bytes, " +
                        std::to_string(data_bytes) + " are there");
  // The format fixes the file's length (Gwyddion refuses any other too): bytes
  // past the data mean the header and the data are not from one write.
  if (data_bytes != count * 4)
    throw FileError(path, data_at + count * 4,
                    std::to_string(data_bytes - count * 4) + " bytes follow the " + std::to_string(xres) + "x" +
                        std::to_string(yres) +
                        " samples the header announces: the header and the data do not belong together "
                        "(two writers at once, or a damaged file)");
  layout.data_at = data_at;
  layout.count = count;
  layout.z_scale = pow10_int(z.power10);
  return layout;
}

// Decodes the `m` float32 samples at `p` into `out`, in the map's unit,
// counting the NaN/Inf ones on the way (`index0`: the first one's index in
// the map, for the warning's byte offset). One pass, no per-sample call.
void decode_samples(GsfLayout& layout, const std::uint8_t* p, std::size_t m, double* out, std::size_t index0) {
  const double z_scale = layout.z_scale;
  std::size_t bad = 0;
  for (std::size_t k = 0; k < m; ++k) {
    std::uint32_t u;
    std::memcpy(&u, p + 4 * k, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    out[k] = double(std::bit_cast<float>(u)) * z_scale;
    bad += std::isfinite(out[k]) ? 0 : 1;
  }
  if (bad > 0 && layout.non_finite == 0)
    layout.first_non_finite =
        index0 + std::size_t(std::find_if(out, out + m, [](double v) { return !std::isfinite(v); }) - out);
  layout.non_finite += bad;
}

// Samples are decoded a block at a time into a buffer that stays in the
// cache, then appended to the reserved map (no zero-fill, no per-sample
// capacity check); the file is read through one buffer of 256 KiB.
constexpr std::size_t kBlock = 2048;
constexpr std::size_t kChunk = std::size_t(256) << 10;

// Appends the float32 samples in `bytes` (a multiple of 4) to the map.
void append_samples(GsfLayout& layout, std::span<const std::uint8_t> bytes) {
  std::vector<double>& data = layout.map.data;
  double block[kBlock];
  const std::size_t n = bytes.size() / 4;
  for (std::size_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::size_t m = std::min(kBlock, n - k0);
    decode_samples(layout, bytes.data() + 4 * k0, m, block, data.size());
    data.insert(data.end(), block, block + m);
  }
}

core::AfmFile finish_file(GsfLayout& layout, const std::string& path) {
  core::AfmFile file;
  file.path = path;
  file.format = "gsf";
  file.channels.push_back(std::move(layout.map));
  if (layout.non_finite > 0) warn_non_finite(file, 0, layout.non_finite, layout.data_at + 4 * layout.first_non_finite);
  return file;
}

}  // namespace

core::AfmFile read_gsf_bytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  GsfLayout layout = parse_header(bytes, bytes.size(), path);
  reserve_samples(layout.map.data, layout.count);
  append_samples(layout, bytes.subspan(layout.data_at));
  return finish_file(layout, path);
}

// The file in pieces through one buffer of kChunk bytes: the header first, read until its NUL and padding are in,
// then the samples, refilled as they are decoded.
struct GsfSampleReader::State {
  explicit State(const std::string& p) : path(p), in(p) {}
  std::string path;
  FileReader in;
  GsfLayout layout;
  std::vector<std::uint8_t> buffer;
  std::size_t at = 0, end = 0;  // the bytes of `buffer` not decoded yet
  std::size_t decoded = 0;      // samples given out
};

GsfSampleReader::GsfSampleReader(const std::string& path) : s_(std::make_unique<State>(path)) {
  FileReader& in = s_->in;
  std::vector<std::uint8_t>& head = s_->buffer;
  std::size_t nul = std::string_view::npos;
  while (in.offset() < in.size()) {
    const std::size_t at = head.size();
    head.resize(at + kChunk);
    head.resize(at + in.read(head.data() + at, kChunk));
    if (at == 0 && head.size() >= kMagic.size() &&
        std::string_view(reinterpret_cast<const char*>(head.data()), kMagic.size()) != kMagic)
      break;  // not a .gsf: parse_header refuses it without the rest
    if (nul == std::string_view::npos) nul = find_nul(head, at);
    if (nul != std::string_view::npos && head.size() >= nul + 4) break;
  }
  s_->layout = parse_header(head, in.size(), path);
  // The samples that came with the header are the first ones decoded.
  s_->at = s_->layout.data_at;
  s_->end = head.size();
}

GsfSampleReader::~GsfSampleReader() = default;

const core::HeightMap& GsfSampleReader::channel() const { return s_->layout.map; }

std::size_t GsfSampleReader::read(std::span<double> out) {
  State& s = *s_;
  const std::size_t count = s.layout.count;
  std::size_t n = 0;
  while (n < out.size() && s.decoded < count) {
    if (s.end - s.at < 4) {
      // A partial sample (0-3 bytes) moves to the front and is completed.
      const std::size_t carry = s.end - s.at;
      std::memmove(s.buffer.data(), s.buffer.data() + s.at, carry);
      s.buffer.resize(kChunk);
      s.end = carry + s.in.read(s.buffer.data() + carry, kChunk - carry);
      s.at = 0;
      if (s.end < 4) throw FileError(s.path, std::size_t(s.in.offset()), "file ends inside the data");
    }
    const std::size_t m = std::min({out.size() - n, (s.end - s.at) / 4, count - s.decoded});
    decode_samples(s.layout, s.buffer.data() + s.at, m, out.data() + n, s.decoded);
    s.at += 4 * m;
    n += m;
    s.decoded += m;
  }
  // Past the last sample the file has been read whole (its length is the
  // header's): refused now if it changed meanwhile, before anything is kept.
  if (s.decoded == count && n > 0) s.in.finish();
  return n;
}

core::AfmFile GsfSampleReader::finish(std::vector<double> data) {
  s_->layout.map.data = std::move(data);
  return finish_file(s_->layout, s_->path);
}

core::AfmFile read_gsf(const std::string& path) {
  GsfSampleReader reader(path);
  std::vector<double> data;
  reserve_samples(data, std::size_t(reader.channel().xres) * std::size_t(reader.channel().yres));
  double block[kBlock];
  while (const std::size_t n = reader.read(block)) data.insert(data.end(), block, block + n);
  return reader.finish(std::move(data));
}

}  // namespace telenano::io
