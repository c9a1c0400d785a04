// `telenano forces`: the non-contact forces of Sec. 6.3 (vdW, capillary,
// electrostatic and their total) against the separation h, as CSV.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "physics/core/json.hpp"
#include "physics/forces/surface_forces.hpp"

namespace telenano::app {

namespace {
// CSV text of a number; -0 is written 0.
std::string csv(double x) { return json::format_number(x == 0 ? 0.0 : x); }
}  // namespace

int cmd_forces(const Argv& argv) {
  Args args("telenano forces", "(--preset NAME | --params FILE) [--h-m LIST] [--phase approach|retract] [--set K=V,...]",
            "Surface forces between the tip and the sample (thesis Sec. 6.3, ERRATA) against the separation h.\n"
            "CSV on stdout with the columns h_m,F_vdw_N,F_cap_N,F_el_N,F_total_N (attractive forces negative).\n"
            "On approach the meniscus exists for h <= meniscus_formation_distance_m; on retraction (coming from\n"
            "contact) for h <= meniscus_break_distance_m.");
  add_param_options(args);
  args.option("--h-m", "LIST", "separations in m, comma-separated (default: a0 to 30 nm in 0.1 nm steps)")
      .option("--phase", "approach|retract", "which side of the capillary hysteresis (default approach)")
      .option("--pair", "tip-sample|tip-particle|particle-substrate",
              "the interacting pair: the tip on the flat (default), the tip on a particle (Derjaguin, Eq. 7.3)\n"
              "      or the particle on the substrate");
  if (!args.parse(argv)) return 0;
  const physics::Params params = params_from_args(args);
  const std::string pair = args.choice("--pair", "tip-sample", {"tip-sample", "tip-particle", "particle-substrate"});
  const physics::Phase phase =
      args.choice("--phase", "approach", {"approach", "retract"}) == "approach" ? physics::Phase::approach
                                                                                : physics::Phase::retract;
  const physics::SurfaceForceParams s = pair == "tip-sample"     ? physics::tip_sample_forces(params)
                                        : pair == "tip-particle" ? physics::tip_particle_forces(params)
                                                                 : physics::particle_substrate_forces(params);
  std::vector<double> h = args.numbers("--h-m", 1, 1000000, 1e-12, 1.0);
  if (!args.has("--h-m"))
    for (double x = s.a0_m; x <= 30e-9 + 1e-15; x += 0.1e-9) h.push_back(x);

  std::cout << "h_m,F_vdw_N,F_cap_N,F_el_N,F_total_N\n";
  for (double x : h) {
    const physics::SurfaceForces f = physics::surface_forces(s, x, phase);
    std::cout << csv(x) << ',' << csv(f.vdw_N) << ',' << csv(f.cap_N)
              << ',' << csv(f.el_N) << ',' << csv(f.total_N) << '\n';
  }
  return 0;
}

}  // namespace telenano::app
