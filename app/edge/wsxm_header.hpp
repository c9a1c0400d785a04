// WSxM (.stp .top ...) headers, read by telenano itself after Gwyddion has
// imported the data: the header is text ("[Control] X Amplitude: 2 µm"), and
// files from WSxM write that µ as the Latin-1 byte 0xB5, which Gwyddion 2.62
// does not take for micro: such a file comes back 1000 times too small
// (AFM-SPM/AFMReader's sample_1_um_scale.stp: 2 µm read as 2 nm). Where the
// header says a size in Latin-1 µ and Gwyddion's size is 1/1000 of it, the
// lateral sizes are scaled back, with a warning; any other
// disagreement is a warning only.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "physics/core/height_map.hpp"

namespace telenano::edge {

struct WsxmLength {
  double value_m = 0;       // the header's value in metres
  bool latin1_micro = false;  // written with the byte 0xB5 for µ
};

// "X Amplitude" -> its value, from a WSxM header (the text before "[Header
// end]"); nullopt when the key or a number with a length unit is not there.
std::optional<WsxmLength> wsxm_length(std::string_view header, std::string_view key);

// The correction described above, on a file Gwyddion imported from `path`.
void correct_wsxm_latin1_micro(core::AfmFile& file, const std::string& path);

}  // namespace telenano::edge
