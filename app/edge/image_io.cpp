#include "app/edge/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/edge/png_codec.hpp"
#include "app/edge/tiff_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/io/file_bytes.hpp"

namespace telenano::edge {

namespace {

// A sidecar is a dozen keys; a megabyte is not one.
constexpr std::uint64_t kMaxSidecarBytes = 64u << 10;
// An image telenano reads: 2^28 16-bit pixels take 512 MiB, compressed less.
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 30;

struct Sidecar {
  std::optional<double> xreal_m, yreal_m, xoff_m, yoff_m, z_min, z_max, xres, yres;
  std::optional<std::string> title, xy_unit, z_unit;
};

Sidecar read_sidecar(const std::string& path) {
  Sidecar s;
  std::error_code ec;
  // Absent: no sidecar. Present but special (a FIFO, a folder): refused by
  // parse_file for what it is, without waiting on it.
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec))) return s;
  json::Value doc;
  try {
    doc = json::parse_file(path, kMaxSidecarBytes, "sidecar");
  } catch (const InputError& e) {
    throw FileError(path, e.what());
  }
  if (!doc.is_object()) throw FileError(path, "the sidecar is not a JSON object");
  for (const auto& [key, value] : doc.as_object()) {
    auto number = [&, &key = key, &value = value]() {
      if (!value.is_number() || !std::isfinite(value.as_number()))
        throw FileError(path, "sidecar key '" + key + "' must be a finite number");
      return value.as_number();
    };
    auto text = [&, &key = key, &value = value]() {
      if (!value.is_string()) throw FileError(path, "sidecar key '" + key + "' must be a string");
      return value.as_string();
    };
    if (key == "telenano_image") {
      if (number() != 1) throw FileError(path, "sidecar version " + json::format_number(number()) + " is not 1");
    } else if (key == "xreal_m") s.xreal_m = number();
    else if (key == "yreal_m") s.yreal_m = number();
    else if (key == "xoff_m") s.xoff_m = number();
    else if (key == "yoff_m") s.yoff_m = number();
    else if (key == "z_min") s.z_min = number();
    else if (key == "z_max") s.z_max = number();
    else if (key == "xres") s.xres = number();
    else if (key == "yres") s.yres = number();
    else if (key == "title") s.title = text();
    else if (key == "xy_unit") s.xy_unit = text();
    else if (key == "z_unit") s.z_unit = text();
    else
      throw FileError(path, "unknown sidecar key '" + key +
                                "' (known: telenano_image, title, xres, yres, xreal_m, yreal_m, xoff_m, yoff_m, "
                                "xy_unit, z_unit, z_min, z_max)");
  }
  return s;
}

}  // namespace

bool is_image_path(const std::string& path) {
  const std::string ext = io::lower_extension(path);
  return ext == ".png" || ext == ".tif" || ext == ".tiff";
}

std::string sidecar_path(const std::string& image_path) { return image_path + ".json"; }

core::AfmFile read_image(const std::string& path, const ImageOptions& options) {
  const std::vector<std::uint8_t> bytes = io::read_file_bytes(path, kMaxImageBytes);
  if (bytes.empty()) throw FileError(path, 0, "empty file");
  GreyRaster image;
  if (is_png(bytes))
    image = decode_png_grey(bytes, path);
  else if (is_tiff(bytes))
    image = decode_tiff_grey(bytes, path);
  else
    throw FileError(path, 0, "cannot decode it as a PNG or TIFF image (neither signature)");
  const double full_scale = image.full_scale();  // 0: the values are z themselves

  const std::string side_path = sidecar_path(path);
  const Sidecar side = read_sidecar(side_path);
  core::HeightMap map;
  map.xres = image.width;
  map.yres = image.height;
  if ((side.xres && *side.xres != map.xres) || (side.yres && *side.yres != map.yres))
    throw FileError(side_path, "sidecar says " + json::format_number(side.xres.value_or(map.xres)) + "x" +
                                   json::format_number(side.yres.value_or(map.yres)) + " pixels, the image has " +
                                   std::to_string(map.xres) + "x" + std::to_string(map.yres));
  const auto xreal = options.xreal_m ? options.xreal_m : side.xreal_m;
  const auto yreal = options.yreal_m ? options.yreal_m : (options.xreal_m ? options.xreal_m : side.yreal_m);
  if (!xreal || !yreal)
    throw FileError(path, "the image does not say its physical size: give --size-m X[,Y] or a sidecar " + side_path);
  map.xreal_m = *xreal;
  map.yreal_m = *yreal;
  map.xoff_m = side.xoff_m.value_or(0.0);
  map.yoff_m = side.yoff_m.value_or(0.0);
  map.xy_unit = side.xy_unit.value_or("m");
  map.z_unit = options.z_unit ? *options.z_unit : side.z_unit.value_or("m");
  map.title = side.title.value_or(std::filesystem::path(path).stem().string());
  if (!(std::isfinite(map.xreal_m) && map.xreal_m > 0 && std::isfinite(map.yreal_m) && map.yreal_m > 0))
    throw FileError(std::filesystem::exists(side_path) ? side_path : path, "physical size must be positive");

  map.data.resize(std::size_t(map.xres) * std::size_t(map.yres));
  if (full_scale > 0) {
    const auto z_min = options.z_min ? options.z_min : side.z_min;
    const auto z_max = options.z_max ? options.z_max : side.z_max;
    if (!z_min || !z_max)
      throw FileError(path, "the image does not say its z range: give --z-range MIN,MAX or a sidecar " + side_path);
    const double step = (*z_max - *z_min) / full_scale;
    for (std::size_t k = 0; k < map.data.size(); ++k) map.data[k] = *z_min + double(image.levels[k]) * step;
  } else {
    for (std::size_t k = 0; k < map.data.size(); ++k) map.data[k] = image.values[k];
  }
  core::AfmFile file;
  file.path = path;
  file.format = io::lower_extension(path) == ".png" ? "png" : "tiff";
  file.channels.push_back(std::move(map));
  return file;
}

json::Value image_sidecar(const core::HeightMap& map, double z_min, double z_max) {
  json::Value s;
  s["telenano_image"] = 1;
  s["title"] = map.title;
  s["xres"] = map.xres;
  s["yres"] = map.yres;
  s["xreal_m"] = map.xreal_m;
  s["yreal_m"] = map.yreal_m;
  s["xoff_m"] = map.xoff_m;
  s["yoff_m"] = map.yoff_m;
  s["xy_unit"] = map.xy_unit;
  s["z_unit"] = map.z_unit;
  s["z_min"] = z_min;
  s["z_max"] = z_max;
  return s;
}

std::size_t write_image(const core::HeightMap& map, const std::string& path) {
  map.validate();
  if (!is_image_path(path)) throw InputError(path + ": not an image extension (.png, .tif, .tiff)");
  const core::HeightStats st = core::stats(map);
  const bool any_finite = st.non_finite < map.data.size();
  const double z_min = any_finite ? st.min : 0.0;
  const double z_max = any_finite ? st.max : 0.0;
  const double span = z_max - z_min;
  std::vector<std::uint16_t> levels(map.data.size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double z = map.data[k];
    double g = 0;
    if (std::isfinite(z) && span > 0) g = std::round((z - z_min) / span * 65535.0);
    levels[k] = std::uint16_t(std::clamp(g, 0.0, 65535.0));
  }
  const std::vector<std::uint8_t> encoded = io::lower_extension(path) == ".png"
                                                ? encode_png(levels.data(), map.xres, map.yres, 1, 16, -1, path)
                                                : encode_tiff_grey16(levels.data(), map.xres, map.yres, path);
  // Each file whole or not at all (the image first: a sidecar never
  // describes an image that is not there).
  core::write_file_atomically(path, encoded);
  core::write_file_atomically(sidecar_path(path), image_sidecar(map, z_min, z_max).dump_pretty() + "\n");
  return st.non_finite;
}

}  // namespace telenano::edge
