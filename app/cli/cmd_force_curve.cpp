// `telenano force-curve`: an approach–retract curve of a parameter set with
// a chosen contact model (Sec. 6.4.5, Figs. 6.8–6.12), written as CSV, with
// its jump-in, pull-off, unloading slope and hysteresis on stdout as JSON.
#include <cmath>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/forces/tip_sample_law.hpp"
#include "physics/params/dynamics_params.hpp"
#include "physics/probe/force_curve.hpp"

namespace telenano::app {

namespace {

physics::ContactModelKind model_from(const std::string& name) {
  if (name == "hertz") return physics::ContactModelKind::hertz;
  if (name == "dmt") return physics::ContactModelKind::dmt;
  if (name == "jkr") return physics::ContactModelKind::jkr;
  return physics::ContactModelKind::md;
}

void write_curve_csv(const physics::ForceCurve& curve, const std::string& path) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  out << "t_s,z_m,h_m,zeta_m,F_N,phase\n";
  for (const auto& p : curve.points)
    out << json::format_number(p.t_s) << ',' << json::format_number(p.z_m) << ',' << json::format_number(p.h_m)
        << ',' << json::format_number(p.zeta_m) << ',' << json::format_number(p.F_N) << ','
        << (p.retract ? "retract" : "approach") << '\n';
  file.commit();
}

// The options that set a parameter of the set by its own name.
const std::vector<NamedParam> kNamed = {
    {"--speed-m-per-s", "force_curve_speed_m_per_s", "V", "base speed"},
    {"--start-gap-m", "force_curve_start_gap_m", "Z", "start and end base gap"},
    {"--max-load-N", "force_curve_max_load_N", "F", "turn-around load"},
    {"--step-m", "force_curve_step_m", "D", "base step between points"},
};

}  // namespace

int cmd_force_curve(const Argv& argv) {
  Args args("telenano force-curve", "--preset P --model M [options] -o curve.csv",
            "Simulate a tip approaching a flat sample, indenting it up to a maximum load and retracting\n"
            "(Sec. 6.4.5): surface forces out of contact, the contact model M in contact, the point-mass\n"
            "cantilever between them. The jump to contact, the unloading slope, the adhesion hysteresis and\n"
            "the pull-off come out of the simulation. Writes CSV (t_s, z_m, h_m, zeta_m, F_N, phase) with\n"
            "z the base gap (the gap of the undeflected tip), h the tip gap, zeta = h - z the deflection,\n"
            "F = k_c zeta, phase approach|retract. Prints one JSON object: jump_in_z_m (base gap of the jump\n"
            "into contact, null without one), pulloff_N (most attractive force while retracting),\n"
            "contact_slope_N_per_m (-dF/dz over the upper half of the unloading curve), hysteresis_J (-closed\n"
            "integral of F dz), and the model, mode, points and maximum load.\n"
            "quasi-static: equilibrium at every point, jumps located by bisection; dynamic: Eq. 3.6 integrated\n"
            "at the given speed (slower; the curve shows the ringing after each jump).");
  add_param_options(args);
  args.option("--model", "M", "contact model: hertz, dmt, jkr or md (default: the set's contact_model)")
      .option("--mode", "MODE", "quasi-static (default) or dynamic");
  add_named_params(args, kNamed);
  args.option("--contact-rule", "R", "plus-surface (default: surface forces stay on in contact, so the contact\n"
                                      "hysteresis dissipates) or contact-only (Eq. 3.6 literally; docs/physics.md 5.1)")
      .output("FILE", "CSV file to write");
  if (!args.parse(argv)) return 0;
  if (!args.has("--output")) args.fail("an output file is needed: -o curve.csv");
  const physics::Params params = params_from_args(args, kNamed);
  const std::string default_model = physics::contact_model_name(params.interaction.contact_model);
  const std::string model_name = args.choice("--model", default_model, {"hertz", "dmt", "jkr", "md"});
  const std::string mode_name = args.choice("--mode", "quasi-static", {"quasi-static", "dynamic"});
  const physics::ForceCurveMode mode =
      mode_name == "dynamic" ? physics::ForceCurveMode::dynamic : physics::ForceCurveMode::quasi_static;

  physics::TipSampleLawOptions law_options;
  if (args.choice("--contact-rule", "plus-surface", {"plus-surface", "contact-only"}) == "contact-only")
    law_options.rule = physics::ContactForceRule::contact_only;
  const physics::TipSampleLaw law(params, model_from(model_name), law_options);
  const physics::ForceCurveOptions options = physics::force_curve_options(params, mode);
  const physics::ForceCurve curve = physics::simulate_force_curve(physics::cantilever_mode(params), law, options);
  const std::string path = args.str("--output");
  write_curve_csv(curve, path);

  const physics::ForceCurveSummary& s = curve.summary;
  json::Value out;
  out["jump_in_z_m"] = json::number_or_null(s.jump_in_z_m);
  out["pulloff_N"] = json::number_or_null(s.pulloff_N);
  out["contact_slope_N_per_m"] = json::number_or_null(s.contact_slope_N_per_m);
  out["hysteresis_J"] = s.hysteresis_J;
  out["model"] = model_name;
  out["mode"] = mode_name;
  out["max_load_N"] = s.max_load_N;
  out["points"] = curve.points.size();
  out["output"] = path;
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
