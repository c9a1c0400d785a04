// `telenano convert IN OUT [--channel N] [--level none|plane|rows]`: convert
// between height-map formats, chosen by the extensions.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/file_info.hpp"
#include "app/edge/height_file.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/io/native.hpp"

namespace telenano::app {

void declare_image_options(Args& args);
edge::LoadOptions load_options_from(const Args& args);

int cmd_convert(const Argv& argv) {
  Args args("telenano convert", "IN OUT [options]",
            "Convert a height-map file. Formats come from the extensions: .gwy .gsf .txt .csv .png .tif .tiff\n"
            "for OUT; IN may also be any vendor format Gwyddion reads. .gwy keeps every channel unless\n"
            "--channel picks one; the other formats hold one channel (default 0). Images get a sidecar\n"
            "OUT.json with their physical size and z range. Prints what was written as JSON.");
  args.positional("IN", "input file").positional("OUT", "output file (.gwy .gsf .txt .csv .png .tif .tiff)");
  args.option("--channel", "N", "channel index to convert (see telenano info; default: all for .gwy, else 0)")
      .option("--level", "none|plane|rows", "levelling before writing: least-squares plane, row medians (default none)");
  declare_image_options(args);
  if (!args.parse(argv)) return 0;
  const std::string in = args.positional_at(0);
  const std::string out = args.positional_at(1);
  const std::string level = args.choice("--level", "none", {"none", "plane", "rows"});
  const bool to_gwy = io::format_for_extension(out) == io::NativeFormat::kGwy;
  if (!to_gwy && !edge::is_image_path(out) && !io::format_for_extension(out))
    args.fail("OUT '" + out + "': unknown extension (use one of " + edge::writable_extensions() + ")");

  core::AfmFile file = edge::load_height_file(in, load_options_from(args));
  print_file_warnings(std::cerr, "convert", file);
  const long long count = static_cast<long long>(file.channels.size());
  std::vector<std::size_t> picked;
  if (args.has("--channel")) {
    const long long n = args.integer("--channel", 0, 0, 1 << 30);
    if (n >= count)
      args.fail("--channel " + std::to_string(n) + ": " + in + " has " + std::to_string(count) + " channel" +
                (count == 1 ? " (index 0)" : "s (0-" + std::to_string(count - 1) + ")"));
    picked.push_back(std::size_t(n));
  } else if (to_gwy) {
    for (std::size_t k = 0; k < file.channels.size(); ++k) picked.push_back(k);
  } else {
    picked.push_back(0);
    if (count > 1)
      std::cerr << "telenano convert: note: " << in << " has " << count << " channels; writing channel 0 '"
                << file.channels[0].title << "' (pick another with --channel N)\n";
  }

  core::AfmFile result;
  result.path = out;
  for (std::size_t k : picked) {
    core::HeightMap map = std::move(file.channels[k]);  // each picked once: no copy of the samples
    if (level == "plane") core::level_plane(map);
    if (level == "rows") core::level_rows_median(map);
    result.channels.push_back(std::move(map));
  }
  const std::size_t lost = edge::save_height_file(result, out);
  if (lost > 0)
    std::cerr << "telenano convert: warning: " << out << ": " << lost
              << " NaN/Inf samples written as grey 0 (an image cannot hold them)\n";

  json::Value report;
  report["input"] = in;
  report["output"] = out;
  report["input_format"] = file.format;
  json::Value& channels = report["channels"] = json::Array{};
  for (std::size_t k : picked) channels.push_back(double(k));
  report["level"] = level;
  std::cout << report.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
