// `telenano scaling`: scaling factors by each rule of Sec. 5.1.1 (Goldfarb's
// structural and surface rules, the heuristic range rule 5.3), the step
// counts N_p and N_f (5.4), and the scan-speed limit (5.6), as JSON.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/scaling_inputs.hpp"
#include "haptics/control/scaling.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

namespace {
json::Value rule_json(const haptics::ScalingRule& r) {
  json::Value v;
  v["alpha_p"] = r.alpha_p;
  v["alpha_f"] = r.alpha_f;
  v["master_force_span_N"] = r.master_force_span_N;
  return v;
}
}  // namespace

int cmd_scaling(const Argv& argv) {
  Args args("telenano scaling", "[--preset P] [options]",
            "Scaling factors for teleoperation (thesis Sec. 5.1-5.2): alpha_p and alpha_f by Goldfarb's\n"
            "structural (alpha_f = 1/alpha_p) and surface (alpha_f = 1/alpha_p^2) rules and by the heuristic\n"
            "range rule (Eq. 5.3), the step counts N_p, N_f of the slave (Eq. 5.4) and the master, and the\n"
            "scan-speed limit v_s <= Delta_L f_m (Eq. 5.6). Defaults are the worked example of Sec. 5.1.1;\n"
            "a preset supplies k_c, S, the initial height and the stage resolution where it has them.");
  declare_scaling_options(args);
  if (!args.parse(argv)) return 0;
  const ScalingInputs in = read_scaling_options(args);
  const haptics::ScalingReport r = haptics::compute_scaling(in.slave, in.master, in.feature_length_m);

  json::Value out;
  json::Value alpha_p, alpha_f, rules;
  alpha_p["structural"] = r.structural.alpha_p;
  alpha_p["surface"] = r.surface.alpha_p;
  alpha_p["heuristic"] = r.heuristic.alpha_p;
  alpha_f["structural"] = r.structural.alpha_f;
  alpha_f["surface"] = r.surface.alpha_f;
  alpha_f["heuristic"] = r.heuristic.alpha_f;
  out["alpha_p"] = alpha_p;
  out["alpha_f"] = alpha_f;
  rules["structural"] = rule_json(r.structural);
  rules["surface"] = rule_json(r.surface);
  rules["heuristic"] = rule_json(r.heuristic);
  out["rules"] = rules;
  out["N_p"] = r.N_p;
  out["N_f"] = r.N_f;
  out["master_N_p"] = r.master_N_p;
  out["master_N_f"] = r.master_N_f;
  out["speed_limit_m_per_s"] = r.speed_limit_m_per_s;
  json::Value details;
  details["slave_range_m"] = r.slave_range_m;
  details["delta_max_limit_m"] = r.delta_max_limit_m;
  details["force_noise_N"] = r.force_noise_N;
  details["force_step_N"] = r.force_step_N;
  details["delta_f_N"] = r.delta_f_N;
  details["f_s_limit_N"] = r.f_s_limit_N;
  details["closed_loop"] = in.slave.closed_loop;
  details["master_range_m"] = in.master.range_m;
  details["master_bandwidth_Hz"] = r.bandwidth_Hz;
  details["feature_length_m"] = r.feature_length_m;
  if (!in.preset.empty()) details["preset"] = in.preset;
  out["details"] = details;
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
