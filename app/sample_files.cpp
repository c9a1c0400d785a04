#include "app/sample_files.hpp"

#include "physics/io/native.hpp"

namespace telenano::app {

std::string sample_output_formats() { return ".gwy .gsf .txt .csv"; }

void check_sample_output(const std::string& path, const Args& args) {
  if (!io::format_for_extension(path))
    args.fail("-o " + path + ": unknown output extension (use one of " + sample_output_formats() + ")");
}

std::string write_sample(const SimulatedSample& simulated, const std::string& path) {
  const auto format = io::format_for_extension(path);
  physics::AfmFile file;
  file.path = path;
  file.channels.push_back(simulated.scan);
  if (format == io::NativeFormat::kGwy && simulated.request.scan.mode != physics::ScanMode::true_surface)
    file.channels.push_back(simulated.sample.surface);
  if (file.channels.size() > 1)
    io::write_native(file, path);
  else
    io::write_native(simulated.scan, path);
  return format ? io::format_name(*format) : "";
}

}  // namespace telenano::app
