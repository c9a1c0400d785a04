// `telenano task-serve`: the slave's side of `assemble --slave net://`
// (served_task_rig.hpp, docs/network.md): the link's server
// (haptics/link/slave_server.hpp) with the task rig behind the simulated
// DAQ board as its slave and world.
#include "app/cli/cli_args.hpp"
#include "app/cli/serve_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/taskserve/commands.hpp"
#include "app/taskserve/served_task_rig.hpp"
#include "haptics/slaves/slave_factory.hpp"

namespace telenano::app {

int cmd_task_serve(const Argv& argv) {
  Args args("telenano task-serve", "--listen HOST:PORT [--slave comedi:sim|comedi:RIG.json] [--key-file FILE] [--sessions N]",
            "Serve the task rig of telenano assemble over the network link (docs/network.md, \"Assembling\n"
            "across the link\"): for each master session (telenano assemble --slave net://HOST:PORT) the\n"
            "virtual rig the master describes (its sample's particles and substrate, its parameter set by name,\n"
            "its seed) behind the simulated DAQ board, driven by the thesis DAQ rig slave of --slave (its\n"
            "safety included) through the link's own; the optical microscope's frames, the AFM scan and the\n"
            "rig's truth go to the master on request over the authenticated TCP channel. Observers (telenano\n"
            "gui --observe) watch the stream. Prints the same JSON lines as telenano slave-serve.");
  add_serve_options(args);
  args.option("--slave", "SLAVE",
              "the rig file of the DAQ rig slave: comedi:sim (assets/rigs/thesis-daq-sim.json, default) or\n"
              "comedi:RIG.json with device sim (the board whose world is the task rig)");
  if (!args.parse(argv)) return 0;
  const std::string slave = args.str("--slave", "comedi:sim");
  const haptics::SlaveSpec spec = haptics::parse_slave_spec(slave);
  if (spec.kind != haptics::SlaveKind::comedi)
    args.fail("--slave " + slave + ": the task rig is served on the simulated DAQ board: comedi:sim or comedi:RIG.json");
  const haptics::RigConfig rig_file = haptics::load_slave_rig(spec, rig_path_of(spec));
  if (rig_file.device != "sim")
    args.fail("--slave " + slave + ": device " + rig_file.device +
              ": the task rig lives on the simulated board (device sim)");

  link::SlaveServerConfig config = serve_config(args);
  config.slave_kind = "comedi";
  config.open_slave = [rig_file](const json::Value& simulator) -> std::unique_ptr<haptics::SlaveDevice> {
    return std::make_unique<taskserve::ServedTaskRig>(taskserve::parse_task_rig_request(simulator), rig_file);
  };
  return run_slave_server(config, slave, json::Value(json::Object{}));
}

}  // namespace telenano::app
