// `telenano info FILE`: what a height-map file holds, as one JSON object.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/file_info.hpp"
#include "app/edge/height_file.hpp"

namespace telenano::app {

// The options both info and convert take for images without a sidecar.
void declare_image_options(Args& args) {
  args.option("--size-m", "X[,Y]", "physical size of an image (PNG/TIFF) without a sidecar, in metres")
      .option("--z-range", "MIN,MAX", "z of grey 0 and of full scale, for an image without a sidecar")
      .option("--z-unit", "UNIT", "z unit of an image without a sidecar (default m)")
      .option("--gwyddion-timeout-s", "S", "time limit for a Gwyddion import (default 60)");
}

edge::LoadOptions load_options_from(const Args& args) {
  edge::LoadOptions o;
  if (args.has("--size-m")) {
    const auto size = args.numbers("--size-m", 1, 2, 1e-15, 1e3);
    o.image.xreal_m = size[0];
    o.image.yreal_m = size.size() > 1 ? size[1] : size[0];
  }
  if (args.has("--z-range")) {
    const auto range = args.numbers("--z-range", 2, 2, -1e30, 1e30);
    if (!(range[1] > range[0])) args.fail("--z-range: MAX must be larger than MIN");
    o.image.z_min = range[0];
    o.image.z_max = range[1];
  }
  if (args.has("--z-unit")) o.image.z_unit = args.str("--z-unit");
  o.gwyddion_timeout_s = args.number("--gwyddion-timeout-s", 60, 1, 3600);
  return o;
}

int cmd_info(const Argv& argv) {
  Args args("telenano info", "FILE [options]",
            "Print what a height-map file holds as one JSON object: its format and, per channel, the\n"
            "index (0, 1, ...), id (the file's own channel number, e.g. /3/data of a .gwy; --channel takes\n"
            "either: N or id:K), title, pixels, physical size and offsets (m), z unit and z min/max/mean/RMS.\n"
            "Reads .gwy .gsf .txt, 16-bit .png/.tif with a sidecar IMAGE.json (or --size-m and --z-range),\n"
            "and vendor formats through Gwyddion when it is installed. A bad file exits 2 with one line\n"
            "naming the file, the byte offset and the reason; a folder, FIFO or device is refused.");
  args.positional("FILE", "the file to describe");
  declare_image_options(args);
  if (!args.parse(argv)) return 0;
  const std::string path = args.positional_at(0);
  const core::AfmFile file = edge::load_height_file(path, load_options_from(args));
  print_file_warnings(std::cerr, "info", file);
  std::cout << file_info_json(file, path).dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
