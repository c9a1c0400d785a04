#include "app/edge/height_file.hpp"

#include <filesystem>
#include <system_error>

#include "app/edge/controller_scan.hpp"
#include "app/edge/gwyddion_import.hpp"
#include "physics/core/error.hpp"
#include "physics/io/file_bytes.hpp"
#include "physics/io/native.hpp"

namespace telenano::edge {

core::AfmFile load_height_file(const std::string& path, const LoadOptions& options) {
  if (is_controller_path(path)) return grab_controller_scan(path);  // a controller's current scan
  if (io::detect_native_format(path)) return io::read_native(path);  // also reports a missing file
  if (is_image_path(path)) {
    const std::string ext = io::lower_extension(path);
    std::error_code ec;
    const bool described =
        options.image.any() || std::filesystem::exists(std::filesystem::symlink_status(sidecar_path(path), ec));
    if (ext == ".png" || described || !options.use_gwyddion || gwyddion_program().empty())
      return read_image(path, options.image);
    // A TIFF without a sidecar may be a vendor file Gwyddion knows (Park,
    // JPK); a plain TIFF is a picture without a physical size.
    const auto module = gwyddion_identify(path, options.gwyddion_timeout_s);
    if (module && !is_generic_image_module(*module)) return import_with_gwyddion(path, options.gwyddion_timeout_s);
    return read_image(path, options.image);
  }
  if (!options.use_gwyddion) throw FileError(path, "not a format telenano reads itself (.gwy .gsf .txt .png .tif)");
  return import_with_gwyddion(path, options.gwyddion_timeout_s);
}

const char* writable_extensions() { return ".gwy .gsf .txt .csv .png .tif .tiff"; }

std::size_t save_height_file(const core::HeightMap& map, const std::string& path) {
  if (is_image_path(path)) return write_image(map, path);
  if (!io::format_for_extension(path))
    throw InputError(path + ": unknown output extension (use one of " + writable_extensions() + ")");
  io::write_native(map, path);
  return 0;
}

std::size_t save_height_file(const core::AfmFile& file, const std::string& path) {
  if (is_image_path(path)) {
    if (file.channels.size() != 1)
      throw InputError(path + ": an image holds one channel, the input has " + std::to_string(file.channels.size()) +
                       " (pick one with --channel)");
    return write_image(file.channels[0], path);
  }
  if (!io::format_for_extension(path))
    throw InputError(path + ": unknown output extension (use one of " + writable_extensions() + ")");
  io::write_native(file, path);
  return 0;
}

}  // namespace telenano::edge
