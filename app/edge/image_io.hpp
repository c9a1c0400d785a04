// 16-bit PNG and TIFF height maps (libpng, libtiff: app/edge/png_codec, tiff_codec). An image holds only grey levels,
// so the physical size and z range travel beside it, in a sidecar JSON file
// IMAGE.json (e.g. scan.png.json), or come from options:
//
//   {
//     "telenano_image": 1,            format version
//     "title": "Topography",
//     "xres": 512, "yres": 512,       must match the image when present
//     "xreal_m": 1e-05, "yreal_m": 1e-05,
//     "xoff_m": 0, "yoff_m": 0,       optional, default 0
//     "xy_unit": "m",                 optional, default "m"
//     "z_unit": "m",                  optional, default "m"
//     "z_min": -2e-09, "z_max": 3e-09 grey 0 -> z_min, full scale -> z_max
//   }
//
// Grey level g of an image with full scale G (65535 for 16 bit, 255 for 8)
// is z = z_min + g/G·(z_max - z_min). 32-bit float TIFFs hold z itself.
// Pixel row 0 is the top row, as in HeightMap.
#pragma once

#include <optional>
#include <string>

#include "physics/core/height_map.hpp"
#include "physics/core/json.hpp"

namespace telenano::edge {

// What the user gives on the command line; each overrides the sidecar.
struct ImageOptions {
  std::optional<double> xreal_m, yreal_m;
  std::optional<double> z_min, z_max;
  std::optional<std::string> z_unit;
  bool any() const { return xreal_m || yreal_m || z_min || z_max || z_unit; }
};

// ".png", ".tif", ".tiff" (any case).
bool is_image_path(const std::string& path);
// IMAGE + ".json".
std::string sidecar_path(const std::string& image_path);

// Read a grey PNG/TIFF (8 or 16 bit; colour is converted to grey; float32
// TIFF as z values). telenano::FileError when the image cannot be decoded,
// the sidecar is malformed, or the physical size or z range is unknown.
core::AfmFile read_image(const std::string& path, const ImageOptions& options = {});

// Write the map as a 16-bit grey image (format by extension) and its sidecar.
// NaN/Inf samples become grey 0; returns how many there were.
std::size_t write_image(const core::HeightMap& map, const std::string& path);

// The sidecar for a map written with the given z range.
json::Value image_sidecar(const core::HeightMap& map, double z_min, double z_max);

}  // namespace telenano::edge
