// `telenano sample KIND -o OUT [options]`: a virtual sample's simulated AFM
// scan, written in the format OUT's extension names; a JSON summary on stdout.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/sample_files.hpp"
#include "app/cli/sample_options.hpp"

namespace telenano::app {

int cmd_sample(const Argv& argv) {
  Args args("telenano sample", "KIND -o OUT [options]",
            "Generate a virtual sample and its simulated AFM scan (docs/samples.md) and write it to OUT;\n"
            "the format follows OUT's extension (" +
                sample_output_formats() +
                "). A .gwy file also holds the true surface as a second channel.\n"
                "Prints a JSON summary: output, format, kind, mode, sizes, tip, particles.");
  args.positional("KIND", sample_kind_help());
  args.output("OUT", "the file to write (required)");
  add_sample_options(args);
  if (!args.parse(argv)) return 0;
  const std::string out_path = args.str("--output");
  if (out_path.empty()) args.fail("missing -o OUT");
  check_sample_output(out_path, args);

  const SimulatedSample simulated = simulate_sample(args.positional_at(0), args);
  const std::string format = write_sample(simulated, out_path);

  json::Value out;
  out["output"] = out_path;
  out["format"] = format;
  const json::Value summary = sample_summary(simulated);
  for (const auto& [key, value] : summary.as_object()) out[key] = value;
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app
