// `telenano calibrate deflection|spring-constant|stage --slave S [-o cal.json]
// [--save] [--plot PNG]`: the calibrations of a new cantilever and the stage
// (haptics/calibration/calibrations.hpp, docs/rig.md), one JSON object with
// the value, its uncertainty and the data it came from; saved as a
// calibration file (rig keys, the date and the cantilever's name) that the
// slave applies (?cal=FILE, or RIG.cal.json beside the rig file by itself).
#include <iostream>

#include "app/cli/calibration_run.hpp"
#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/cli/stop_signals.hpp"
#include "app/edge/assets.hpp"
#include "app/edge/line_plot.hpp"

namespace telenano::app {

int cmd_calibrate(const Argv& argv) {
  std::string kinds;  // the kinds as the wizard describes them too (calibration_run.cpp)
  for (const CalibrationKindInfo& k : calibration_kinds())
    kinds += "  " + std::string(k.name) + std::string(17 - std::string(k.name).size(), ' ') + k.what + "\n";
  Args args("telenano calibrate", "deflection|spring-constant|stage --slave S [-o cal.json] [--save] [--plot PNG]",
            "Calibrate a new cantilever or the stage on any slave (docs/rig.md):\n" + kinds +
                "Prints one JSON object: the value (k_c_N_per_m, S_m_per_V, V_off_V, per-axis settling_time_s and\n"
                "overshoot), its uncertainty and the data it came from. -o FILE saves a calibration file (rig keys,\n"
                "the date and the cantilever's name; merged with what FILE holds), --save saves it as RIG.cal.json\n"
                "beside the rig file, which the slave then applies by itself (or ?cal=FILE on --slave).\n"
                "The default slave is the in-process Nano Simulator with its thermal noise on (the app's\n"
                "Calibration mode runs the same calibrations as a wizard).");
  args.positional("KIND", "deflection | spring-constant | stage");
  add_slave_options(args);
  add_param_options(args);
  args.output("FILE", "save the calibration file here");
  args.flag("--save", "save it as RIG.cal.json beside the slave's rig file");
  args.option("--plot", "FILE.png", "draw the data and the fit")
      .option("--cantilever", "NAME", "the cantilever's name (default: the rig file's)")
      .option("--rate-hz", "R", "spring-constant: sampling rate (default: 1e6, a DAQ board's fastest)")
      .option("--samples", "N", "spring-constant: samples (default 1048576)")
      .option("--temperature-K", "T", "spring-constant: the cantilever's temperature (default: the set's temperature_K)")
      .option("--step-m", "D", "stage: step size (default 0.5e-6, Fig. 3.17)")
      .option("--repeats", "N", "stage: steps there and back, averaged (default 8)");
  if (!args.parse(argv)) return 0;
  const std::optional<CalibrationKind> kind = parse_calibration_kind(args.positional_at(0));
  if (!kind) args.fail("unknown calibration '" + args.positional_at(0) + "' (expected deflection, spring-constant or stage)");
  const physics::Params params = has_param_source(args) ? params_from_args(args)
                                                        : physics::load_params(edge::preset_path("thesis-6.7.1"), param_overrides(args));
  CalibrationSettings settings = default_calibration_settings(params);
  if (auto name = args.opt_str("--cantilever")) settings.cantilever = *name;
  settings.spring.temperature_K = args.number("--temperature-K", settings.spring.temperature_K, 1, 1000);
  settings.spring.rate_hz = args.number("--rate-hz", settings.spring.rate_hz, 1e3, 1e8);
  settings.spring.samples = static_cast<std::size_t>(args.integer("--samples", 1 << 20, 4096, 1 << 22));
  settings.stage.step_m = args.number("--step-m", settings.stage.step_m, 10e-9, 10e-6);
  settings.stage.repeats = static_cast<int>(args.integer("--repeats", settings.stage.repeats, 1, 100));
  auto slave = open_calibration_slave(args, params, *kind);
  // --save needs a file of the user's own to write beside (checked before anything moves).
  const std::optional<std::string> save_path = calibration_save_path(*slave);
  if (args.has("--save") && !save_path)
    args.fail("--save needs a rig file of your own (comedi:RIG.json, ?rig=) or ?cal=FILE: give -o FILE instead");

  const CalibrationOutcome outcome = run_calibration(*kind, *slave, params, settings, &stop_on_signals());
  json::Value out = outcome.result;
  out["status"] = slave_json(slave->device().status());
  // Save: -o FILE, and/or --save beside the rig file.
  json::Array saved;
  if (auto path = args.opt_str("--output")) save_calibration(*path, outcome), saved.emplace_back(*path);
  if (args.has("--save")) save_calibration(*save_path, outcome), saved.emplace_back(*save_path);
  out["saved"] = json::Value(saved);
  if (auto plot = args.opt_str("--plot")) edge::write_plot_png(*plot, calibration_panels(outcome));
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace telenano::app
