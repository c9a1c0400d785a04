// Benchmark: the 11 um push at 1 um/s of Sec. 7.6.3 (preset thesis-7.5.4),
// simulated against real time (the target is >= 100x), and the same push
// for every set of docs/pushing.md Sec. 6 (physics/pushing/push_sets.hpp).
#include <algorithm>

#include "app/bench/bench.hpp"
#include "app/edge/assets.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/pushing/push_run.hpp"
#include "physics/pushing/push_sets.hpp"

namespace telenano::app {

namespace {

// The simulator's counters, in the result's key order.
const json::Fields<physics::PushState> kCounterFields = {
    TELENANO_JSON_MEMBERS(physics::PushState, quasi_static_steps, rejected_steps),
    json::field("slip_events", &physics::PushState::events),
    TELENANO_JSON_MEMBERS(physics::PushState, event_substeps, lcp_pivots, warm_solves, regularised_solves, faults)};

json::Value time_push(const std::string& overrides, int reps) {
  const physics::Params p =
      physics::load_params(edge::preset_path(std::string(physics::kPushPreset)),
                           overrides.empty() ? physics::ParamOverrides{} : physics::parse_overrides(overrides));
  const physics::PushModel m = physics::make_push_model(p);
  physics::PushRunOptions o;
  o.distance_m = 11e-6;
  o.record = false;
  o.sample_step_m = 11e-6 / 4000;  // the stepping of `telenano push` (4000 rows)
  std::vector<double> wall;
  physics::PushRun run;
  for (int i = 0; i < reps; ++i) {
    run = physics::run_push(m, o);
    wall.push_back(run.wall_s);
  }
  const double median = percentiles(wall).median;
  json::Value out;
  out["simulated_s"] = run.final_state.time_s;
  out["wall_median_s"] = median;
  out["faster_than_real_time"] = median > 0 ? run.final_state.time_s / median : 0.0;
  out["behaviour"] = physics::push_behaviour_name(run.motion.behaviour);
  json::put(out, run.final_state, kCounterFields);
  return out;
}

}  // namespace

json::Value bench_push(const BenchOptions& options) {
  const int reps = options.quick ? 1 : 5;
  json::Value out;
  // Every set of docs/pushing.md Sec. 6, keyed by its name with '_' for
  // '-' and '.' (thesis_7_5_4, sliding, stick_slip, rolling).
  for (const physics::PushSet& set : physics::push_sets()) {
    std::string key(set.name);
    std::replace(key.begin(), key.end(), '-', '_');
    std::replace(key.begin(), key.end(), '.', '_');
    out[key] = time_push(std::string(set.overrides), reps);
  }
  return out;
}

}  // namespace telenano::app
