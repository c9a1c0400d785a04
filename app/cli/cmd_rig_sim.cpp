// `telenano rig-sim --nanonis-port PORT [--bind 127.0.0.1] [--preset P]
// [--sample KIND|FILE] [--set K=V,...]`: a Nanonis-protocol server backed by
// the Nano Simulator (haptics/rigsim), for training, demos and tests. It
// prints one JSON line when it listens and serves until SIGINT or SIGTERM.
#include <filesystem>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "app/cli/sample_options.hpp"
#include "app/cli/stop_signals.hpp"
#include "app/edge/assets.hpp"
#include "app/edge/height_file.hpp"
#include "haptics/rigsim/rig_sim_server.hpp"
#include "physics/core/error.hpp"
#include "physics/imaging/dilation.hpp"
#include "physics/imaging/tip_shape.hpp"

namespace telenano::app {

int cmd_rig_sim(const Argv& argv) {
  Args args("telenano rig-sim", "--nanonis-port PORT [--bind 127.0.0.1] [--preset P] [--sample KIND|FILE] [--set K=V,...]",
            "A virtual AFM behind the SPECS Nanonis TCP programming interface (docs/rig.md): the Nano Simulator's\n"
            "stage, cantilever (with thermal noise), sample, surface forces and contact, answering ZCtrl.*,\n"
            "FolMe.*, Signals.NamesGet/ValsGet, Scan.FrameGet/BufferGet/FrameDataGrab and OsciHR.* exactly as\n"
            "the protocol document gives them, and every other function with the protocol's error. Serves\n"
            "several clients; prints one JSON line when it listens ({\"nanonis_port\": P, ...}) and runs\n"
            "until SIGINT or SIGTERM. PORT 0 lets the system pick a free port (the line says which).\n"
            "--fault makes it misbehave on purpose from a request on, for testing clients.");
  args.option("--nanonis-port", "PORT", "TCP port to listen on (0: any free one)")
      .option("--bind", "ADDR", "address to listen on (default 127.0.0.1; 0.0.0.0 serves the network)")
      .option("--sample", "KIND|FILE", "the sample under the tip: " + sample_kind_help() + ", or a height-map file (default flat)")
      .option("--gap-m", "G", "the tip starts this far above the surface (default 1e-6)")
      .option("--seed", "N", "noise seed (default 1)")
      .option("--fault", "KIND", std::string("misbehave: ") + rigsim::fault_kind_names() + " (default none)")
      .option("--fault-after", "N", "requests served normally before the fault (default 0)")
      .option("--fault-delay-s", "T", "the late fault's delay (default 0.5)");
  add_param_options(args);
  add_sample_options(args);
  if (!args.parse(argv)) return 0;
  if (!args.has("--nanonis-port")) args.fail("--nanonis-port is required");
  rigsim::RigSimOptions options;
  options.port = static_cast<int>(args.integer("--nanonis-port", 0, 0, 65535));
  options.bind = args.str("--bind", "127.0.0.1");
  options.fault.kind = rigsim::parse_fault_kind(args.str("--fault", "none"));
  options.fault.after_requests = static_cast<std::uint64_t>(args.integer("--fault-after", 0, 0, 1000000000));
  options.fault.delay_s = args.number("--fault-delay-s", 0.5, 0, 60);

  const std::string preset = args.str("--preset", "thesis-6.7.1");
  const physics::Params params = args.has("--params") ? params_from_args(args)
                                                      : physics::load_params(edge::preset_path(preset), param_overrides(args));
  rigsim::VirtualAfmOptions afm;
  afm.gap_m = args.number("--gap-m", 1e-6, 1e-9, 50e-6);
  afm.seed = static_cast<std::uint64_t>(args.integer("--seed", 1, 0, 1000000000));
  std::string sample_name = "flat";
  const physics::TipShape tip = physics::TipShape::cone(params.tip.half_angle_deg, params.tip.radius_m);
  if (auto sample = args.opt_str("--sample")) {
    sample_name = *sample;
    core::HeightMap surface;
    if (std::filesystem::exists(*sample)) {
      for (const auto& name : sample_option_names())
        if (args.has(name)) args.fail(name + " describes a virtual sample, not the file " + *sample);
      const core::AfmFile file = edge::load_height_file(*sample);
      surface = file.channels.at(0);
      afm.scan = surface;
    } else {
      const SimulatedSample s = simulate_sample(*sample, args);
      surface = s.sample.surface;
      afm.scan = s.scan;
    }
    afm.surface = physics::dilate(surface, tip);
    afm.x0_m = surface.xoff_m + 0.5 * surface.xreal_m;
    afm.y0_m = surface.yoff_m + 0.5 * surface.yreal_m;
  } else {
    afm.scan = core::HeightMap(64, 64, 10e-6, 10e-6);
    afm.scan.title = "flat";
    afm.x0_m = afm.y0_m = 5e-6;
  }
  rigsim::VirtualAfm virtual_afm(params, afm);
  rigsim::RigSimServer server(virtual_afm, options);

  json::Value line;
  line["nanonis_port"] = server.port();
  line["bind"] = options.bind;
  line["preset"] = args.has("--params") ? args.str("--params") : preset;
  line["sample"] = sample_name;
  json::Value signals;
  signals["Z (m)"] = rigsim::VirtualAfm::kZ;
  signals["Deflection (V)"] = rigsim::VirtualAfm::kDeflection;
  signals["X (m)"] = rigsim::VirtualAfm::kX;
  signals["Y (m)"] = rigsim::VirtualAfm::kY;
  line["signals"] = signals;
  line["fault"] = args.str("--fault", "none");
  std::cout << line.dump() << std::endl;

  server.run(stop_on_signals());
  return 0;
}

}  // namespace telenano::app
