// 8-bit PNG pictures of rendered views (OpenCV at the app edge): the
// snapshot output, golden images in tests.
#pragma once

#include <string>

#include "render/image.hpp"

namespace telenano::app {

// RGBA or RGB (render::Image channel order) to PNG. FileError on failure.
void write_png(const render::Image& image, const std::string& path);
// A PNG as RGBA. FileError when it cannot be decoded.
render::Image read_png(const std::string& path);

}  // namespace telenano::app
