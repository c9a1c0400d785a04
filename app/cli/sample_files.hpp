// Writing a simulated sample to a file, by the output's extension (through
// app/edge/height_file's saver). Shared by `telenano sample` and `telenano demo`.
#pragma once

#include <string>

#include "app/cli/cli_args.hpp"
#include "app/cli/sample_options.hpp"

namespace telenano::app {

// The extensions a sample can be written as, for help texts.
std::string sample_output_formats();
// Fails (through args.fail, before any work is done) when the extension of
// `path` is not one of them.
void check_sample_output(const std::string& path, const Args& args);
// Writes the scan (and, in a .gwy file, the true surface as channel 1 unless
// the scan is the true surface; a .png/.tif gets its sidecar IMAGE.json).
// Returns the format's name ("gwy", "gsf", "txt", "csv", "png", "tif").
// Throws telenano::FileError when the file cannot be written.
std::string write_sample(const SimulatedSample& simulated, const std::string& path);

}  // namespace telenano::app
