// 8-bit PNG pictures of rendered views (libpng, app/edge/png_codec): the
// snapshot output, golden images in tests.
#pragma once

#include <string>

#include "physics/core/image.hpp"

namespace telenano::edge {

// RGBA or RGB (core::Image channel order) to PNG. FileError on failure.
void write_png(const core::Image& image, const std::string& path);
// A PNG as RGBA. FileError when it cannot be decoded.
core::Image read_png(const std::string& path);

}  // namespace telenano::edge
