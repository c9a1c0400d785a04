// `telenano scaling`: scaling factors by each rule of Sec. 5.1.1 (Goldfarb's
// structural and surface rules, the heuristic range rule 5.3), the step
// counts N_p and N_f (5.4), and the scan-speed limit (5.6), as JSON.
#include <iostream>
#include <utility>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/scaling_inputs.hpp"
#include "haptics/control/scaling.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {

// The members of the JSON object, in its order (docs/haptics.md).
const json::Fields<haptics::ScalingRule> kRuleFields = {
    TELENANO_JSON_MEMBERS(haptics::ScalingRule, alpha_p, alpha_f, master_force_span_N)};
const json::Fields<haptics::ScalingReport> kStepFields = {
    TELENANO_JSON_MEMBERS(haptics::ScalingReport, N_p, N_f, master_N_p, master_N_f, speed_limit_m_per_s)};
const json::Fields<haptics::ScalingReport> kSlaveDetailFields = {TELENANO_JSON_MEMBERS(
    haptics::ScalingReport, slave_range_m, delta_max_limit_m, force_noise_N, force_step_N, delta_f_N, f_s_limit_N)};
const json::Fields<haptics::ScalingReport> kMasterDetailFields = {
    json::field("master_bandwidth_Hz", &haptics::ScalingReport::bandwidth_Hz),
    TELENANO_JSON_MEMBERS(haptics::ScalingReport, feature_length_m)};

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
  const std::pair<const char*, const haptics::ScalingRule*> by_rule[] = {
      {"structural", &r.structural}, {"surface", &r.surface}, {"heuristic", &r.heuristic}};
  for (const auto& [name, rule] : by_rule) {
    alpha_p[name] = rule->alpha_p;
    alpha_f[name] = rule->alpha_f;
    rules[name] = json::object(*rule, kRuleFields);
  }
  out["alpha_p"] = alpha_p;
  out["alpha_f"] = alpha_f;
  out["rules"] = rules;
  json::put(out, r, kStepFields);
  json::Value details = json::object(r, kSlaveDetailFields);
  details["closed_loop"] = in.slave.closed_loop;
  details["master_range_m"] = in.master.range_m;
  json::put(details, r, kMasterDetailFields);
  if (!in.preset.empty()) details["preset"] = in.preset;
  out["details"] = details;
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
