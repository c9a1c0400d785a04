// Benchmark of the network link (docs/network.md "Measured"):
//  link  the table: touch-si and touch-mica through the in-process link
//        (haptics/link/linked_slave.hpp, the emulator both ways, simulated
//        clock) with each scheme at round trips 0, 10, 50, 100, 200 ms and
//        losses 0, 1, 10 %: stable, contact, steady ratios, rms force
//        error against the undelayed run, largest force felt, largest slave
//        force against its limit, drift. --quick: round trips 0 and 200 ms,
//        losses 0 and 10 %.
#include <cmath>

#include "app/bench/bench.hpp"
#include "app/edge/assets.hpp"
#include "haptics/link/link_experiment.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

namespace {

physics::Params link_scenario_params(const haptics::ScenarioSetup& setup) {
  physics::ParamOverrides overrides;
  if (!setup.preset_overrides.empty()) overrides = physics::parse_overrides(setup.preset_overrides);
  return physics::load_params(edge::preset_path(setup.preset), overrides);
}

json::Value number_or_null(double x) { return std::isfinite(x) ? json::Value(x) : json::Value(nullptr); }

json::Value cell_json(const link::LinkCellResult& r) {
  json::Value c;
  c["scenario"] = r.scenario;
  c["scheme"] = r.scheme;
  c["rtt_ms"] = r.rtt_s * 1e3;
  c["loss"] = r.loss;
  c["stable"] = r.stable;
  c["growing_oscillation"] = r.growing_oscillation;
  c["oscillation_N"] = r.oscillation_N;
  c["master_energy_min_J"] = r.master_energy_min_J;
  c["network_energy_min_J"] = r.network_energy_min_J;
  c["contact"] = r.contact;
  c["contact_time_s"] = number_or_null(r.contact_time_s);
  c["steady_force_ratio"] = number_or_null(r.steady_force_ratio);
  c["steady_position_ratio"] = number_or_null(r.steady_position_ratio);
  c["rms_force_error_N"] = r.rms_force_error_N;
  c["max_felt_N"] = r.max_felt_N;
  c["max_slave_force_N"] = r.max_slave_force_N;
  c["force_limit_N"] = r.force_limit_N;
  c["within_limit"] = r.within_limit;
  c["force_limit_ticks"] = r.force_limit_ticks;
  c["drift_m"] = r.drift_m;
  c["measured_rtt_ms"] = number_or_null(r.mean_rtt_s * 1e3);
  c["slave_faults"] = r.slave_faults;
  c["compute_per_tick_us"] = r.compute_per_tick_s * 1e6;
  return c;
}

}  // namespace

json::Value bench_link(const BenchOptions& options) {
  const std::vector<double> rtts_ms = options.quick ? std::vector<double>{0, 200} : std::vector<double>{0, 10, 50, 100, 200};
  const std::vector<double> losses = options.quick ? std::vector<double>{0, 0.1} : std::vector<double>{0, 0.01, 0.1};
  json::Array cells;
  for (const char* name : {"touch-si", "touch-mica"}) {
    const haptics::ScenarioSetup setup = haptics::scenario_setup(name);
    const physics::Params params = link_scenario_params(setup);
    const link::LinkReference reference = link::run_reference(setup, params);
    for (int k = 0; k < link::kSchemeCount; ++k) {
      const auto scheme = static_cast<link::Scheme>(k);
      for (double rtt : rtts_ms)
        for (double loss : losses) {
          link::LinkCellOptions o;
          o.scheme = scheme;
          o.rtt_s = rtt * 1e-3;
          o.loss = loss;
          o.scheme_params = link::scenario_scheme_params(setup, scheme);
          cells.push_back(cell_json(link::run_link_cell(setup, params, o, reference)));
        }
    }
  }
  json::Value out;
  out["link"] = "in-process (haptics/link/linked_slave.hpp): both ends and the emulator on the simulated clock";
  out["cells"] = json::Value(cells);
  return out;
}

}  // namespace telenano::app
