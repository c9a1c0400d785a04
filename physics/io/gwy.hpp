// Gwyddion native files (.gwy): the GWYP serialization Gwyddion 2 writes, and
// the older GWYO one that files from Gwyddion 1 still carry.
//
// Layout (all integers little-endian):
//   file      = magic "GWYP" | "GWYO", then one serialized object (GwyContainer)
//   object    = type name NUL, u32 size of the components that follow, components
//   component = name NUL, one type byte, value
//     b c: 1 byte   i: i32   q: i64   d: f64   s: NUL-terminated string
//     o: object   C I Q D S O: u32 count, then that many char/i32/i64/f64/string/object
//   GWYO containers differ: each item is u32 GType, key NUL, value (the
//   objects inside them use the component form above).
// A channel is the GwyDataField at key "/N/data" (xres, yres, xreal, yreal,
// xoff, yoff, si_unit_xy and si_unit_z as GwySIUnit{unitstr}, data as D), its
// title the string "/N/data/title", its metadata the container "/N/meta".
//
// Values in a .gwy are in SI base units: Gwyddion drops any prefix in a
// stored unit string (chip.gwy says "nm" for data in metres), and so do we.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::io {

// Read every data-field channel, in channel-number order. `path` names the
// input in errors. Throws telenano::FileError (file, byte offset, reason).
core::AfmFile read_gwy(const std::string& path);
core::AfmFile read_gwy_bytes(std::span<const std::uint8_t> bytes, const std::string& path);

// Write the channels as /N/data (GWYP) with titles and metadata, N each
// channel's channel_id when all have distinct ones (a .gwy converted to .gwy
// keeps its numbers), else 0, 1, ...
// Throws telenano::InputError for a map that fails validate(), FileError when
// the file cannot be written or would exceed the format's 4 GiB.
void write_gwy(const core::AfmFile& file, const std::string& path);
void write_gwy(const core::HeightMap& map, const std::string& path);
std::vector<std::uint8_t> gwy_bytes(std::span<const core::HeightMap> channels);

// One channel whose samples are not held: `header` gives the shape, sizes,
// units, title and metadata (its data are ignored), `samples` the
// xres*yres values in order, a block at a time, as they are written (fills
// the span it is given, returns how many; see ByteWriter::F64Source). The
// file is byte for byte what write_gwy writes for the map with those
// samples, and is replaced whole or not at all: an exception from
// `samples` leaves no file and the old one as it was.
using SampleSource = std::function<std::size_t(std::span<double> block)>;
void write_gwy_streamed(const core::HeightMap& header, const std::string& path, const SampleSource& samples);

}  // namespace telenano::io
