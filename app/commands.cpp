#include "app/commands.hpp"

#include <iostream>

#include "app/cli_args.hpp"

namespace telenano::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"gui", cmd_gui, "the desktop app (also `telenano` alone): 3-D/2-D/OM views, virtual master, live plots"},
      {"info", cmd_info, "describe a height-map file (.gwy .gsf .txt .png .tif, vendor formats via Gwyddion)"},
      {"convert", cmd_convert, "convert a height-map file between formats, optionally levelled"},
      {"force-curve", cmd_force_curve, "approach-retract force curve of a parameter set and contact model (CSV + JSON)"},
      {"stage-step", cmd_stage_step, "step response of one piezo-stage axis (CSV + settling time JSON)"},
      {"snapshot", cmd_snapshot, "render the 3-D/2-D/OM views of a file or virtual sample to a PNG (offscreen)"},
      {"bench", cmd_bench, "run the speed benchmarks (JSON figures)"},
      {"forces", cmd_forces, "surface forces (vdW, capillary, electrostatic) against the separation, CSV"},
      {"contact", cmd_contact, "contact mechanics (Hertz, DMT, JKR, Maugis-Dugdale): pull-off, radii, curve"},
      {"sample", cmd_sample, "virtual sample and its simulated AFM scan, written to a file"},
      {"demo", cmd_demo, "headless demo: simulated scan of latex particles -> out/demo-scan.gwy, and its info"},
      {"teleop", cmd_teleop, "scaled bilateral teleoperation scenarios of the thesis (log CSV, JSON summary)"},
      {"replay", cmd_replay, "replay a session recording of the app headless: summary JSON, signals CSV"},
      {"push", cmd_push, "simulate pushing a particle (Ch. 7): histories CSV, shear point, behaviour, conditions JSON"},
      {"assemble", cmd_assemble,
       "task-based pushing on the virtual rig (Sec. 7.5.2): calibrations, T1-T3, planner, predictive display; errors"},
      {"tribology", cmd_tribology, "tribology from a zeta_z(t) trace: shearing peaks, mu_s, shear force, a*, behaviour"},
      {"scaling", cmd_scaling, "teleoperation scaling factors, step counts and scan-speed limit (JSON)"},
      {"version", cmd_version, "print the version"},
  };
  return table;
}

int cmd_version(const Argv& argv) {
  Args args("telenano version", "", "Print the telenano version as JSON.");
  if (!args.parse(argv)) return 0;
  std::cout << "{\"version\": \"" TELENANO_VERSION "\"}\n";
  return 0;
}

}  // namespace telenano::app
