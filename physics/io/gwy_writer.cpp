// Writer for Gwyddion native files (GWYP; layout in gwy.hpp). Each channel
// becomes /N/data (GwyDataField), /N/data/title and, when it has metadata,
// /N/meta (a GwyContainer of strings) - what Gwyddion itself writes.
#include <set>

#include "physics/core/error.hpp"
#include "physics/io/byte_writer.hpp"
#include "physics/io/gwy.hpp"

namespace telenano::io {

namespace {

// The channels keep the numbers their file gave them when every one has a
// number and no two share one; otherwise they are numbered 0, 1, ...
bool distinct_ids(std::span<const core::HeightMap> channels) {
  std::set<long> ids;
  for (const auto& map : channels)
    if (map.channel_id < 0 || !ids.insert(map.channel_id).second) return false;
  return true;
}

// Where the samples of the data fields come from.
enum class Samples {
  kCopied,     // into the writer's buffer (gwy_bytes)
  kReferenced, // the maps' arrays, written in place by ByteWriter::write_file
  kStreamed,   // not held at all: the write's source gives xres*yres per map
};

class GwyWriter {
 public:
  explicit GwyWriter(Samples samples) : samples_(samples) {}

  ByteWriter& write(std::span<const core::HeightMap> channels) {
    std::size_t total = 64;
    for (const auto& map : channels) total += (samples_ == Samples::kCopied ? map.data.size() * 8 : 0) + 512;
    w_.reserve(total);
    w_.raw("GWYP");
    const std::size_t top = begin_object("GwyContainer");
    const bool keep_ids = distinct_ids(channels);
    for (std::size_t k = 0; k < channels.size(); ++k) {
      const core::HeightMap& map = channels[k];
      const std::string key = "/" + std::to_string(keep_ids ? map.channel_id : long(k));
      component(key + "/data", 'o');
      data_field(map);
      component(key + "/data/title", 's');
      w_.cstring(map.title);
      if (!map.metadata.empty()) {
        component(key + "/meta", 'o');
        const std::size_t meta = begin_object("GwyContainer");
        for (const auto& [name, value] : map.metadata) {
          if (name.empty()) continue;
          component(name, 's');
          w_.cstring(value);
        }
        end_object(meta);
      }
    }
    end_object(top);
    return w_;
  }

 private:
  Samples samples_;
  ByteWriter w_;

  void component(std::string_view name, char type) {
    w_.cstring(name);
    w_.u8(std::uint8_t(type));
  }
  std::size_t begin_object(std::string_view type_name) {
    w_.cstring(type_name);
    return w_.begin_size();
  }
  void end_object(std::size_t size_pos) {
    if (!w_.end_size(size_pos)) throw InputError("gwy: the data exceed the 4 GiB a .gwy object can hold");
  }
  void si_unit(std::string_view name, const std::string& unit) {
    component(name, 'o');
    const std::size_t obj = begin_object("GwySIUnit");
    component("unitstr", 's');
    w_.cstring(unit);
    end_object(obj);
  }
  void data_field(const core::HeightMap& map) {
    const std::size_t obj = begin_object("GwyDataField");
    component("xres", 'i');
    w_.i32(map.xres);
    component("yres", 'i');
    w_.i32(map.yres);
    component("xreal", 'd');
    w_.f64(map.xreal_m);
    component("yreal", 'd');
    w_.f64(map.yreal_m);
    component("xoff", 'd');
    w_.f64(map.xoff_m);
    component("yoff", 'd');
    w_.f64(map.yoff_m);
    si_unit("si_unit_xy", map.xy_unit);
    si_unit("si_unit_z", map.z_unit);
    component("data", 'D');
    const std::size_t count = std::size_t(map.xres) * std::size_t(map.yres);  // validated: < 2^28
    w_.u32(std::uint32_t(count));
    if (samples_ == Samples::kStreamed) w_.f64_array_streamed(count);
    else if (samples_ == Samples::kReferenced) w_.f64_array_ref(map.data);
    else w_.f64_array(map.data);
    end_object(obj);
  }
};

}  // namespace

namespace {

void check_channels(std::span<const core::HeightMap> channels) {
  if (channels.empty()) throw InputError("gwy: nothing to write (no channels)");
  for (const auto& map : channels) map.validate();
}

// The samples go from the maps straight to the file (one pass, no buffer of
// the output's size).
void stream_gwy(std::span<const core::HeightMap> channels, const std::string& path) {
  check_channels(channels);
  GwyWriter writer(Samples::kReferenced);
  writer.write(channels).write_file(path);
}

}  // namespace

std::vector<std::uint8_t> gwy_bytes(std::span<const core::HeightMap> channels) {
  check_channels(channels);
  GwyWriter writer(Samples::kCopied);
  return std::move(writer.write(channels).bytes());
}

void write_gwy_streamed(const core::HeightMap& header, const std::string& path, const SampleSource& samples) {
  header.validate_header();
  GwyWriter writer(Samples::kStreamed);
  writer.write(std::span(&header, 1)).write_file(path, samples);
}

void write_gwy(const core::AfmFile& file, const std::string& path) { stream_gwy(file.channels, path); }

void write_gwy(const core::HeightMap& map, const std::string& path) { stream_gwy(std::span(&map, 1), path); }

}  // namespace telenano::io
