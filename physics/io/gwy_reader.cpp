// Reader for Gwyddion native files (layout in gwy.hpp). It walks the top
// container, reads /N/data fields, /N/data/title strings and /N/meta
// containers, and skips every other item by its declared size or type after
// checking that size against the bytes its enclosing object has left.
#include <bit>
#include <charconv>
#include <cstring>
#include <map>

#include "physics/core/error.hpp"
#include "physics/io/byte_cursor.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/gwy.hpp"
#include "physics/io/read_checks.hpp"
#include "physics/io/si_unit.hpp"

namespace telenano::io {

namespace {

constexpr std::size_t kMaxNameBytes = 4096;        // keys, component and type names
constexpr std::size_t kMaxStringBytes = 1u << 24;  // string values
constexpr int kMaxContainerDepth = 16;             // nested metadata containers

// GWYP (Gwyddion 2) or GWYO (Gwyddion 1: container items carry a GType).
enum class Dialect { kP, kO };

struct ChannelParts {
  bool has_field = false;
  core::HeightMap map;
  std::size_t data_offset = 0;  // byte offset of the first sample
};

struct ObjectHeader {
  std::string name;
  std::size_t start = 0;  // offset of the type name
  std::size_t end = 0;    // one past the last component byte
};

std::string quoted(std::string_view s) { return "'" + to_valid_utf8(s) + "'"; }

class GwyReader {
 public:
  GwyReader(std::span<const std::uint8_t> bytes, const std::string& path) : c_(bytes, path) {}

  core::AfmFile read() {
    if (c_.size() < 4) c_.fail_at(0, "too short for a Gwyddion file (" + std::to_string(c_.size()) + " bytes)");
    if (std::memcmp(c_.here(), "GWYP", 4) == 0) {
      dialect_ = Dialect::kP;
    } else if (std::memcmp(c_.here(), "GWYO", 4) == 0) {
      dialect_ = Dialect::kO;
    } else {
      c_.fail_at(0, "not a Gwyddion native file (magic is not GWYP or GWYO)");
    }
    c_.seek(4);
    const ObjectHeader top = object_header(c_.size());
    if (top.name != "GwyContainer")
      c_.fail_at(top.start, "top-level object is " + quoted(top.name) + ", expected 'GwyContainer'");
    read_container_items(top, 0, "");
    // The top container is the whole file: bytes after it are another
    // write's (two writers at once, or an append), not part of this one.
    if (top.end != c_.size())
      c_.fail_at(top.end, std::to_string(c_.size() - top.end) +
                              " bytes follow the top-level container: the file's parts do not belong together "
                              "(two writers at once, or a damaged file)");
    return assemble();
  }

 private:
  ByteCursor c_;
  Dialect dialect_ = Dialect::kP;
  std::map<long, ChannelParts> parts_;
  std::map<long, std::string> titles_;
  std::map<long, std::map<std::string, std::string>> metas_;

  // Type name, u32 size; the components must fit inside `end`.
  ObjectHeader object_header(std::size_t end) {
    ObjectHeader h;
    h.start = c_.offset();
    h.name = std::string(c_.cstring(end, kMaxNameBytes, "an object type name"));
    const std::size_t size_at = c_.offset();
    const std::uint32_t size = c_.u32(end);
    if (size > c_.left_before(end))
      c_.fail_at(size_at, "object " + quoted(h.name) + " declares " + std::to_string(size) + " bytes but only " +
                              std::to_string(c_.left_before(end)) + " are left");
    h.end = c_.offset() + size;
    return h;
  }

  std::string peek_object_name(std::size_t end) {
    const std::size_t at = c_.offset();
    std::string name(c_.cstring(end, kMaxNameBytes, "an object type name"));
    c_.seek(at);
    return name;
  }

  void skip_object(std::size_t end) {
    const ObjectHeader h = object_header(end);
    c_.seek(h.end);
  }

  // Skip an array of `count` elements of `elem` bytes, checking the size first.
  void skip_array(std::size_t elem, std::size_t end, const char* what) {
    const std::size_t count_at = c_.offset();
    const std::uint32_t count = c_.u32(end);
    if (count > c_.left_before(end) / elem)
      c_.fail_at(count_at, std::string(what) + " array declares " + std::to_string(count) +
                               " items but the object has only " + std::to_string(c_.left_before(end)) +
                               " bytes left");
    c_.seek(c_.offset() + std::size_t(count) * elem);
  }

  // Skip one value of component type `type` (GWYP letters).
  void skip_value(char type, std::size_t type_at, std::size_t end) {
    switch (type) {
      case 'b':
      case 'c':
        c_.skip(1, end, "a 1-byte value");
        return;
      case 'i':
        c_.skip(4, end, "a 32-bit integer");
        return;
      case 'q':
      case 'd':
        c_.skip(8, end, "an 8-byte value");
        return;
      case 's':
        c_.cstring(end, kMaxStringBytes, "a string value");
        return;
      case 'o':
        skip_object(end);
        return;
      case 'C':
        skip_array(1, end, "char");
        return;
      case 'I':
        skip_array(4, end, "int32");
        return;
      case 'Q':
      case 'D':
        skip_array(8, end, type == 'Q' ? "int64" : "double");
        return;
      case 'S':
      case 'O': {
        // Each element takes at least one byte, so the loop ends with the data.
        const std::uint32_t count = c_.u32(end);
        for (std::uint32_t k = 0; k < count; ++k) {
          if (type == 'S')
            c_.cstring(end, kMaxStringBytes, "a string array element");
          else
            skip_object(end);
        }
        return;
      }
      default:
        c_.fail_at(type_at, "unknown component type byte " + std::to_string(int(static_cast<unsigned char>(type))));
    }
  }

  // GWYO containers name the value type by its GLib GType number.
  char type_of_gtype(std::uint32_t gtype, std::size_t at) {
    switch (gtype) {
      case 20:  // G_TYPE_BOOLEAN
        return 'b';
      case 12:  // G_TYPE_CHAR
      case 16:  // G_TYPE_UCHAR
        return 'c';
      case 24:  // G_TYPE_INT
      case 28:  // G_TYPE_UINT
        return 'i';
      case 32:  // G_TYPE_LONG (64-bit in the files Gwyddion 1 wrote)
      case 36:  // G_TYPE_ULONG
      case 40:  // G_TYPE_INT64
      case 44:  // G_TYPE_UINT64
        return 'q';
      case 60:  // G_TYPE_DOUBLE
        return 'd';
      case 64:  // G_TYPE_STRING
        return 's';
      case 80:  // G_TYPE_OBJECT
        return 'o';
      default:
        c_.fail_at(at, "unknown GWYO item type " + std::to_string(gtype));
    }
  }

  // "/N/rest" -> N and rest; false for other keys.
  static bool split_channel_key(std::string_view key, long* id, std::string_view* rest) {
    if (key.size() < 3 || key[0] != '/') return false;
    const std::size_t slash = key.find('/', 1);
    if (slash == std::string_view::npos || slash == 1 || slash > 10) return false;
    const char* first = key.data() + 1;
    const char* last = key.data() + slash;
    auto [ptr, ec] = std::from_chars(first, last, *id);
    if (ec != std::errc() || ptr != last || *id < 0) return false;
    *rest = key.substr(slash);
    return true;
  }

  // Items of a container until its end. depth 0 is the top level, whose
  // channel keys we interpret; deeper ones are metadata (prefix "a/b/").
  void read_container_items(const ObjectHeader& h, int depth, const std::string& prefix, long meta_id = -1) {
    if (depth > kMaxContainerDepth)
      c_.fail_at(h.start, "containers nested deeper than " + std::to_string(kMaxContainerDepth) + " levels");
    while (c_.offset() < h.end) {
      const std::size_t item_at = c_.offset();
      char type = 0;
      std::string key;
      std::size_t type_at = 0;
      if (dialect_ == Dialect::kO) {
        type_at = c_.offset();
        const std::uint32_t gtype = c_.u32(h.end);
        key = std::string(c_.cstring(h.end, kMaxNameBytes, "a container key"));
        type = type_of_gtype(gtype, type_at);
      } else {
        key = std::string(c_.cstring(h.end, kMaxNameBytes, "a container key"));
        type_at = c_.offset();
        type = char(c_.u8(h.end));
      }
      if (depth == 0)
        read_top_item(key, type, type_at, h.end);
      else
        read_meta_item(prefix + to_valid_utf8(key), type, type_at, h.end, depth, meta_id);
      if (c_.offset() <= item_at) c_.fail_at(item_at, "container item makes no progress");
    }
  }

  void read_top_item(const std::string& key, char type, std::size_t type_at, std::size_t end) {
    long id = 0;
    std::string_view rest;
    if (split_channel_key(key, &id, &rest)) {
      if (rest == "/data" && type == 'o' && peek_object_name(end) == "GwyDataField") {
        read_data_field(id, end);
        return;
      }
      if (rest == "/data/title" && type == 's') {
        titles_[id] = to_valid_utf8(c_.cstring(end, kMaxStringBytes, "a channel title"));
        return;
      }
      if (rest == "/meta" && type == 'o' && peek_object_name(end) == "GwyContainer") {
        const ObjectHeader h = object_header(end);
        read_container_items(h, 1, "", id);
        return;
      }
    }
    skip_value(type, type_at, end);
  }

  void read_meta_item(const std::string& key, char type, std::size_t type_at, std::size_t end, int depth,
                      long id) {
    if (type == 's') {
      metas_[id][key] = to_valid_utf8(c_.cstring(end, kMaxStringBytes, "a metadata string"));
    } else if (type == 'o' && peek_object_name(end) == "GwyContainer") {
      const ObjectHeader h = object_header(end);
      read_container_items(h, depth + 1, key + "/", id);
    } else {
      skip_value(type, type_at, end);
    }
  }

  // A component name and type inside an object; checks the expected type.
  void expect_type(const std::string& name, char type, char expected, std::size_t at) {
    if (type != expected)
      c_.fail_at(at, "component " + quoted(name) + " has type '" + std::string(1, type) + "', expected '" +
                         std::string(1, expected) + "'");
  }

  std::string read_si_unit(std::size_t end) {
    const ObjectHeader h = object_header(end);
    if (h.name != "GwySIUnit") c_.fail_at(h.start, "unit is a " + quoted(h.name) + ", expected 'GwySIUnit'");
    std::string unit;
    while (c_.offset() < h.end) {
      const std::string name(c_.cstring(h.end, kMaxNameBytes, "a component name"));
      const std::size_t type_at = c_.offset();
      const char type = char(c_.u8(h.end));
      if (name == "unitstr" && type == 's')
        unit = std::string(c_.cstring(h.end, kMaxStringBytes, "a unit string"));
      else
        skip_value(type, type_at, h.end);
    }
    // Gwyddion keeps only the base unit; the numbers are already in it.
    return parse_si_unit(unit).base;
  }

  void read_data_field(long id, std::size_t end) {
    const ObjectHeader h = object_header(end);
    ChannelParts parts;
    bool has_xres = false, has_yres = false, has_xreal = false, has_yreal = false, has_data = false;
    long long xres = 0, yres = 0;
    std::size_t data_count = 0, data_count_at = 0;
    core::HeightMap& map = parts.map;
    map.xy_unit = "";
    map.z_unit = "";
    while (c_.offset() < h.end) {
      const std::string name(c_.cstring(h.end, kMaxNameBytes, "a component name"));
      const std::size_t type_at = c_.offset();
      const char type = char(c_.u8(h.end));
      if (name == "xres" || name == "yres") {
        expect_type(name, type, 'i', type_at);
        (name == "xres" ? xres : yres) = c_.i32(h.end);
        (name == "xres" ? has_xres : has_yres) = true;
      } else if (name == "xreal" || name == "yreal" || name == "xoff" || name == "yoff") {
        expect_type(name, type, 'd', type_at);
        const double v = c_.f64(h.end);
        if (name == "xreal") map.xreal_m = v, has_xreal = true;
        if (name == "yreal") map.yreal_m = v, has_yreal = true;
        if (name == "xoff") map.xoff_m = v;
        if (name == "yoff") map.yoff_m = v;
      } else if (name == "si_unit_xy" || name == "si_unit_z") {
        expect_type(name, type, 'o', type_at);
        (name == "si_unit_xy" ? map.xy_unit : map.z_unit) = read_si_unit(h.end);
      } else if (name == "data") {
        expect_type(name, type, 'D', type_at);
        data_count_at = c_.offset();
        const std::uint32_t count = c_.u32(h.end);
        if (count > core::kMaxSamples)
          c_.fail_at(data_count_at, "data array of " + std::to_string(count) + " samples exceeds the 2^28 limit");
        if (count > c_.left_before(h.end) / 8)
          c_.fail_at(data_count_at, "data array declares " + std::to_string(count) + " samples (" +
                                        std::to_string(std::uint64_t(count) * 8) + " bytes) but only " +
                                        std::to_string(c_.left_before(h.end)) + " bytes are left");
        parts.data_offset = c_.offset();
        data_count = count;
        reserve_samples(map.data, count);  // huge pages before the first touch
        map.data.resize(count);
        if constexpr (std::endian::native == std::endian::little) {
          if (count) std::memcpy(map.data.data(), c_.here(), std::size_t(count) * 8);
        } else {
          for (std::size_t k = 0; k < count; ++k) map.data[k] = load_f64le(c_.here() + 8 * k);
        }
        c_.seek(c_.offset() + std::size_t(count) * 8);
        has_data = true;
      } else {
        skip_value(type, type_at, h.end);
      }
    }
    for (auto [has, what] : {std::pair{has_xres, "xres"}, {has_yres, "yres"}, {has_xreal, "xreal"},
                             {has_yreal, "yreal"}, {has_data, "data"}})
      if (!has) c_.fail_at(h.start, "GwyDataField of channel " + std::to_string(id) + " lacks '" + what + "'");
    check_shape(c_.path(), h.start, xres, yres);
    if (std::size_t(xres) * std::size_t(yres) != data_count)
      c_.fail_at(data_count_at, "data array has " + std::to_string(data_count) + " samples, xres*yres is " +
                                    std::to_string(xres * yres));
    check_extent(c_.path(), h.start, map.xreal_m, map.yreal_m, map.xoff_m, map.yoff_m);
    map.xres = int(xres);
    map.yres = int(yres);
    map.channel_id = id;
    parts.has_field = true;
    parts_[id] = std::move(parts);
  }

  core::AfmFile assemble() {
    core::AfmFile file;
    file.path = c_.path();
    file.format = "gwy";
    for (auto& [id, parts] : parts_) {
      if (!parts.has_field) continue;
      if (auto t = titles_.find(id); t != titles_.end()) parts.map.title = t->second;
      if (auto m = metas_.find(id); m != metas_.end()) parts.map.metadata = std::move(m->second);
      file.channels.push_back(std::move(parts.map));
      report_non_finite(file, file.channels.size() - 1, parts.data_offset, 8);
    }
    if (file.channels.empty()) throw FileError(c_.path(), "contains no image channel (no /N/data data field)");
    return file;
  }
};

}  // namespace

core::AfmFile read_gwy_bytes(std::span<const std::uint8_t> bytes, const std::string& path) {
  return GwyReader(bytes, path).read();
}

core::AfmFile read_gwy(const std::string& path) {
  const FileBytes file(path);
  return read_gwy_bytes(file.bytes(), path);
}

}  // namespace telenano::io
