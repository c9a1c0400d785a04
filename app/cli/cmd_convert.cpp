// `telenano convert IN OUT [--channel N] [--level none|plane|rows]`: convert
// between height-map formats, chosen by the extensions.
#include <iostream>
#include <optional>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/file_info.hpp"
#include "app/edge/controller_scan.hpp"
#include "app/edge/height_file.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/utf8.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "physics/io/native.hpp"

namespace telenano::app {

void declare_image_options(Args& args);
edge::LoadOptions load_options_from(const Args& args);

int cmd_convert(const Argv& argv) {
  Args args("telenano convert", "IN OUT [options]",
            "Convert a height-map file. Formats come from the extensions: .gwy .gsf .txt .csv .png .tif .tiff\n"
            "for OUT; IN may also be any vendor format Gwyddion reads. .gwy keeps every channel, with the\n"
            "file's channel numbers, unless --channel picks one; the other formats hold one channel\n"
            "(default 0). Images get a sidecar OUT.json with their physical size and z range. OUT is\n"
            "replaced whole or not at all. Prints what was written as JSON.");
  args.positional("IN", "input file").positional("OUT", "output file (.gwy .gsf .txt .csv .png .tif .tiff)");
  args.option("--channel", "N|id:K",
              "the channel to convert: " + std::string(kChannelHelp) + "; default: all for .gwy, else 0")
      .option("--level", "none|plane|rows", "levelling before writing: least-squares plane, row medians (default none)");
  declare_image_options(args);
  if (!args.parse(argv)) return 0;
  const std::string in = args.positional_at(0);
  const std::string out = args.positional_at(1);
  const std::string level = args.choice("--level", "none", {"none", "plane", "rows"});
  const bool to_gwy = io::format_for_extension(out) == io::NativeFormat::kGwy;
  if (!to_gwy && !edge::is_image_path(out) && !io::format_for_extension(out))
    args.fail("OUT '" + out + "': unknown extension (use one of " + edge::writable_extensions() + ")");

  const edge::LoadOptions load = load_options_from(args);
  // A .gsf to a .gwy as it is (no levelling) is streamed: each block of
  // samples written as it is decoded, no map held (docs/files.md, convert);
  // the same file, the same errors, and the same warnings, printed once the
  // samples are through. Anything else is read whole first.
  std::optional<io::GsfSampleReader> gsf;
  core::AfmFile file;
  if (to_gwy && level == "none" && !edge::is_controller_path(in) &&
      io::detect_native_format(in) == io::NativeFormat::kGsf) {
    gsf.emplace(in);
    file.path = in;
    file.format = "gsf";
    file.channels.push_back(gsf->channel());
  } else {
    file = edge::load_height_file(in, load);
    print_file_warnings(std::cerr, "convert", file);
  }
  const long long count = static_cast<long long>(file.channels.size());
  std::vector<std::size_t> picked;
  std::string note;  // printed once OUT is written (a failure is the one line)
  if (args.has("--channel")) {
    try {
      picked.push_back(pick_channel(file, args.str("--channel")));
    } catch (const InputError& e) {
      args.fail(e.what());
    }
  } else if (to_gwy) {
    for (std::size_t k = 0; k < file.channels.size(); ++k) picked.push_back(k);
  } else {
    picked.push_back(0);
    if (count > 1)
      note = "telenano convert: note: " + core::printable(in) + " has " + std::to_string(count) +
             " channels; writing channel 0 '" + core::printable(file.channels[0].title) +
             "' (pick another with --channel N)\n";
  }

  std::size_t lost = 0;
  if (gsf) {
    io::write_gwy_streamed(file.channels[0], out, [&](std::span<double> block) { return gsf->read(block); });
    file = gsf->finish();
    print_file_warnings(std::cerr, "convert", file);
  } else {
    core::AfmFile result;
    result.path = out;
    for (std::size_t k : picked) {
      core::HeightMap map = std::move(file.channels[k]);  // each picked once: no copy of the samples
      if (level == "plane") core::level_plane(map);
      if (level == "rows") core::level_rows_median(map);
      result.channels.push_back(std::move(map));
    }
    lost = edge::save_height_file(result, out);
  }
  std::cerr << note;
  if (lost > 0)
    std::cerr << "telenano convert: warning: " << core::printable(out) << ": " << lost
              << " NaN/Inf samples written as grey 0 (an image cannot hold them)\n";

  json::Value report;
  report["input"] = in;
  report["output"] = out;
  report["input_format"] = file.format;
  json::Value& channels = report["channels"] = json::Array{};
  for (std::size_t k : picked) channels.push_back(double(k));
  json::Value& ids = report["ids"] = json::Array{};
  for (std::size_t k : picked) ids.push_back(channel_id_of(file.channels[k], k));
  report["level"] = level;
  std::cout << report.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
