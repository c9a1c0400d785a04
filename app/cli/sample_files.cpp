#include "app/cli/sample_files.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "app/edge/height_file.hpp"
#include "app/edge/image_io.hpp"
#include "physics/io/native.hpp"

namespace telenano::app {

std::string sample_output_formats() { return edge::writable_extensions(); }

void check_sample_output(const std::string& path, const Args& args) {
  if (!io::format_for_extension(path) && !edge::is_image_path(path))
    args.fail("-o " + path + ": unknown output extension (use one of " + sample_output_formats() + ")");
}

std::string write_sample(const SimulatedSample& simulated, const std::string& path) {
  core::AfmFile file;
  file.path = path;
  file.channels.push_back(simulated.scan);
  const auto native = io::format_for_extension(path);
  if (native == io::NativeFormat::kGwy && simulated.request.scan.mode != physics::ScanMode::true_surface)
    file.channels.push_back(simulated.sample.surface);
  edge::save_height_file(file, path);
  if (native) return io::format_name(*native);
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return ext.empty() ? "" : ext.substr(1);
}

}  // namespace telenano::app
