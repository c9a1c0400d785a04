// A height map as a control-channel message (control_channel.hpp, type
// image): one JSON line {"xres", "yres", "xreal_m", "yreal_m", "xoff_m",
// "yoff_m", "z_unit"}, a newline, then xres * yres little-endian f64
// heights row by row. The decoder checks the sizes against the body before
// it allocates (a hostile peer's header cannot make it allocate more than
// the body it sent).
#pragma once

#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::link {

std::string encode_height_map(const core::HeightMap& map);
// telenano::InputError when the body is not such a message.
core::HeightMap decode_height_map(const std::string& body);

}  // namespace telenano::link
