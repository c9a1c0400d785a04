// `telenano contact`: a contact model's characteristic values as JSON, or
// its curve (contact radius, load, penetration) as CSV with --table.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "physics/contact/contact.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {
// CSV text of a number; -0 is written 0.
std::string csv(double x) { return json::format_number(x == 0 ? 0.0 : x); }
}  // namespace

namespace {

// The JSON summary, in its order (the keys of --help).
const json::Fields<physics::ContactModel> kSummaryFields = {
    json::field<physics::ContactModel>("model", &physics::ContactModel::name),
    TELENANO_JSON_MEMBERS(physics::ContactModel, reduced_modulus_Pa, K_Pa, tabor_mu, maugis_lambda, pulloff_N,
                          contact_radius_at_pulloff_m, contact_radius_zero_load_m, penetration_at_pulloff_m)};

// The named options, the parameter keys they set and their help (the last
// three are declared below: their help names no key).
const std::vector<NamedParam> kNamed = {
    {"--radius-m", "tip_radius_m", "R", "tip radius"},
    {"--E1-Pa", "tip_youngs_modulus_Pa", "E", "tip Young's modulus"},
    {"--nu1", "tip_poisson_ratio", "N", "tip Poisson ratio"},
    {"--E2-Pa", "sample_youngs_modulus_Pa", "E", "sample Young's modulus"},
    {"--nu2", "sample_poisson_ratio", "N", "sample Poisson ratio"},
    {"--work-J-per-m2", "work_of_adhesion_J_per_m2", "W", "work of adhesion w", "0 gives Hertz"},
    {"--z0-m", "md_z0_m", "Z", "z0 of the Dugdale stress and of Tabor's mu", "default a0 = 1.98e-10"},
    {"--sigma0", "md_sigma0_convention"},
    {"--shape", "tip_shape"},
    {"--half-angle-deg", "tip_half_angle_deg"},
};

physics::ContactModelKind kind_of(const std::string& name) {
  if (name == "hertz") return physics::ContactModelKind::hertz;
  if (name == "dmt") return physics::ContactModelKind::dmt;
  if (name == "jkr") return physics::ContactModelKind::jkr;
  return physics::ContactModelKind::md;
}

// Without a parameter set: each named option validated like a file value.
physics::ContactInputs inputs_from_options(const Args& args, physics::ContactModelKind kind) {
  auto value = [&](const char* option, bool required, double fallback) {
    auto text = args.opt_str(option);
    if (!text) {
      if (required) args.fail(std::string("missing ") + option + " (or give --preset NAME)");
      return fallback;
    }
    const char* key = named_param(kNamed, option).key;
    return physics::validate_param(physics::raw_param_from_text(key, *text, std::string("command line ") + option));
  };
  physics::ContactInputs in;
  in.radius_m = value("--radius-m", true, 0);
  const double E1 = value("--E1-Pa", true, 0);
  const double nu1 = value("--nu1", true, 0);
  const double E2 = value("--E2-Pa", true, 0);
  const double nu2 = value("--nu2", true, 0);
  in.reduced_modulus_Pa = physics::reduced_modulus_Pa(E1, nu1, E2, nu2);
  in.work_J_per_m2 = value("--work-J-per-m2", kind != physics::ContactModelKind::hertz, 0);
  in.z0_m = value("--z0-m", false, physics::find_param("interatomic_distance_m")->default_value);
  in.sigma0 = static_cast<physics::Sigma0Convention>(static_cast<int>(value("--sigma0", false, 0)));
  in.shape = static_cast<physics::ContactGeometry>(static_cast<int>(value("--shape", false, 0)));
  in.half_angle_rad = value("--half-angle-deg", false, 20) * 3.14159265358979323846 / 180;
  return in;
}

}  // namespace

int cmd_contact(const Argv& argv) {
  Args args("telenano contact",
            "--model hertz|dmt|jkr|md (--preset NAME | --params FILE | --radius-m R --E1-Pa E --nu1 N --E2-Pa E "
            "--nu2 N --work-J-per-m2 W [--z0-m Z]) [--table]",
            "Contact mechanics of a sphere on a flat (thesis Sec. 6.4, ERRATA). JSON on stdout:\n"
            "{model, reduced_modulus_Pa (E*), K_Pa (4E*/3), tabor_mu, maugis_lambda, pulloff_N,\n"
            " contact_radius_at_pulloff_m, contact_radius_zero_load_m, penetration_at_pulloff_m};\n"
            "with --table the curve as CSV a_m,P_N,delta_m instead (both branches, a from 0 to 3 a_unit).\n"
            "Pull-off is under load control. Material 1 is the tip, 2 the sample.");
  args.option("--model", "hertz|dmt|jkr|md", "contact model (default: the preset's contact_model)");
  add_param_options(args);
  add_named_params(args, kNamed);
  args.option("--sigma0", "thesis|johnson-greenwood", "sigma0 = 1.03 w/z0 (default) or 16 w/(9 sqrt(3) z0)")
      .option("--shape", "sphere|cone|flat-punch", "tip shape for Hertz (default sphere)")
      .option("--half-angle-deg", "PSI", "cone half angle (default 20)")
      .flag("--table", "print the curve as CSV a_m,P_N,delta_m instead of the JSON summary")
      .option("--points", "N", "rows of --table (default 101)");
  if (!args.parse(argv)) return 0;

  physics::ContactModelKind kind = physics::ContactModelKind::md;
  physics::ContactInputs in;
  if (has_param_source(args)) {
    const physics::Params p = params_from_args(args, kNamed);
    kind = args.has("--model") ? kind_of(args.choice("--model", "md", {"hertz", "dmt", "jkr", "md"}))
                               : p.interaction.contact_model;
    in = physics::contact_inputs(p);
  } else {
    if (args.has("--set")) args.fail("--set needs a parameter set (--preset or --params)");
    if (!args.has("--model")) args.fail("missing --model (hertz|dmt|jkr|md)");
    kind = kind_of(args.choice("--model", "md", {"hertz", "dmt", "jkr", "md"}));
    in = inputs_from_options(args, kind);
  }
  const auto model = physics::make_contact_model(kind, in);

  if (args.has("--table")) {
    const int n = static_cast<int>(args.integer("--points", 101, 2, 1000000));
    std::cout << "a_m,P_N,delta_m\n";
    for (const auto& pt : model->curve(n, model->default_curve_radius_m()))
      std::cout << csv(pt.contact_radius_m) << ',' << csv(pt.load_N) << ','
                << csv(pt.penetration_m) << '\n';
    return 0;
  }
  std::cout << json::object(*model, kSummaryFields).dump() << "\n";
  return 0;
}

}  // namespace telenano::app
