// Gwyddion Simple Field files (.gsf): a text header, NUL padding, then
// little-endian float32 samples, row by row.
//
//   Gwyddion Simple Field 1.0\n        (exactly this first line)
//   XRes = 300\n  YRes = 300\n          (required)
//   XReal = 8e-05\n YReal = 8e-05\n     (optional, default 1)
//   XOffset, YOffset, XYUnits, ZUnits, Title, and any other "Key = Value" lines
//   1 to 4 NUL bytes so that the header length is a multiple of 4
//   XRes*YRes float32 samples
//
// The specification asks for base units; when a file has a prefixed unit
// ("nm") we scale the numbers to the base unit (Gwyddion 2.62 ignores the
// prefix instead). Other keys become metadata.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "physics/core/height_map.hpp"

namespace telenano::io {

core::AfmFile read_gsf(const std::string& path);
core::AfmFile read_gsf_bytes(std::span<const std::uint8_t> bytes, const std::string& path);

// A .gsf read front to back in pieces, its samples handed out a block at a
// time (read_gsf is built on it; `telenano convert` streams a .gsf into a
// .gwy through it without holding the map: docs/files.md, convert).
// The constructor reads the header and makes every refusal of the format
// read_gsf makes (the file's length against the announced samples
// included); read() throws FileError when the file changes while it is
// read, at the latest with the last samples.
class GsfSampleReader {
 public:
  explicit GsfSampleReader(const std::string& path);
  ~GsfSampleReader();
  GsfSampleReader(const GsfSampleReader&) = delete;
  GsfSampleReader& operator=(const GsfSampleReader&) = delete;

  // The channel without its samples (shape, sizes, units, title, metadata).
  const core::HeightMap& channel() const;
  // The next samples (in the map's z unit) into `out`; how many: out.size()
  // but at the end, 0 once all xres*yres are out.
  std::size_t read(std::span<double> out);
  // After the last read(): the file as read_gsf gives it, with `data` as
  // its channel's samples (none for a stream) and the NaN/Inf warning.
  core::AfmFile finish(std::vector<double> data = {});

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// One channel; samples are stored as float32 (about 7 significant digits).
void write_gsf(const core::HeightMap& map, const std::string& path);
std::vector<std::uint8_t> gsf_bytes(const core::HeightMap& map);

}  // namespace telenano::io
