// One loader and one saver for every height-map file the app handles:
// telenano's own formats (io::read_native), images with a sidecar
// (app/edge/image_io) and, for anything else, Gwyddion as a subprocess
// (app/edge/gwyddion_import). Commands, the demo and the GUI use these.
#pragma once

#include <string>

#include "app/edge/image_io.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::edge {

struct LoadOptions {
  ImageOptions image;              // physical size / z range for images
  bool use_gwyddion = true;        // fall back to Gwyddion for unknown formats
  double gwyddion_timeout_s = 60;  // per Gwyddion run
};

// Order: a controller's scan (nanonis://HOST:PORT[/CHANNEL], controller_scan.hpp),
// native formats (by content, then extension), images (.png .tif
// .tiff), Gwyddion. A .tif without sidecar or options goes to Gwyddion first
// (vendor TIFFs such as Park's), then fails with what the image needs.
// Throws telenano::FileError (file, byte offset where known, reason).
core::AfmFile load_height_file(const std::string& path, const LoadOptions& options = {});

// Write by extension: .gwy (all channels), .gsf .txt .csv .png .tif .tiff (one
// channel). Returns the number of NaN/Inf samples an image could not hold.
std::size_t save_height_file(const core::AfmFile& file, const std::string& path);
std::size_t save_height_file(const core::HeightMap& map, const std::string& path);

// The extensions save_height_file accepts, for messages.
const char* writable_extensions();

}  // namespace telenano::edge
