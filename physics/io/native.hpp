// The file formats of telenano_io, chosen by content and extension:
//   .gwy  Gwyddion native (read, write; several channels)
//   .gsf  Gwyddion Simple Field (read, write; one channel)
//   .txt  plain-text matrix, Gwyddion's ASCII export form (read, write; one channel)
//   .csv  one row per sample with columns col,row,x_m,y_m,z_<unit> (write only)
// Images (PNG, TIFF) and vendor formats through Gwyddion live in app/.
#pragma once

#include <optional>
#include <string>

#include "physics/core/height_map.hpp"

namespace telenano::io {

enum class NativeFormat { kGwy, kGsf, kText, kCsv };

// "gwy", "gsf", "txt", "csv".
const char* format_name(NativeFormat format);
// From the extension alone (.gwy .gsf .txt .asc .dat .csv; any case).
std::optional<NativeFormat> format_for_extension(const std::string& path);
// From the first bytes (GWYP/GWYO magic, the GSF magic line), then the
// extension. nullopt: not a format of ours (the caller may try others).
// Throws telenano::FileError when the file cannot be opened.
std::optional<NativeFormat> detect_native_format(const std::string& path);

// Read a file in one of the readable native formats (detected as above).
// Throws telenano::FileError naming the file, the byte offset and the reason,
// also when the format is not one of ours or is write-only (CSV).
core::AfmFile read_native(const std::string& path);

// Write by the extension of `path`. A file with several channels needs .gwy;
// the single-channel formats take one map.
void write_native(const core::HeightMap& map, const std::string& path);
void write_native(const core::AfmFile& file, const std::string& path);

}  // namespace telenano::io
