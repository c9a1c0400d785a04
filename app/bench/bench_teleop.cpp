// Benchmarks of the teleoperation loop:
//  tick      one loop tick (controller + safety + the Nano Simulator slave:
//            MD contact through its table, surface forces, quasi-static
//            cantilever, closed-loop z stage at 20 kHz, deflection reading),
//            median and p99 over ticks in contact; target <= 10 us median.
//  realtime  the loop thread at 1 kHz on the wall clock for 60 s (2 s with
//            --quick) while another thread keeps a core busy: deadline
//            misses and the p99 period error; target < 0.1 % misses.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <thread>

#include "app/bench/bench.hpp"
#include "app/edge/assets.hpp"
#include "haptics/session/scenarios.hpp"
#include "physics/contact/contact.hpp"
#include "physics/core/json_fields.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

namespace {

physics::Params scenario_params(const haptics::ScenarioSetup& setup) {
  physics::ParamOverrides overrides;
  if (!setup.preset_overrides.empty()) overrides = physics::parse_overrides(setup.preset_overrides);
  return physics::load_params(edge::preset_path(setup.preset), overrides);
}

// Sec. 6.7.1's touch on silicon (FRS, MD contact) with a scripted hand
// (haptics/session/scenarios.hpp), the run both benchmarks time.
struct TouchRun {
  haptics::ScenarioSetup setup = haptics::scenario_setup("touch-si");
  physics::Params params = scenario_params(setup);
  haptics::ScriptedOperator hand;
  haptics::ScenarioRunOptions run;
  TouchRun(const std::string& profile, double duration_s) : hand(haptics::parse_builtin_profile(profile, {})) {
    run.controller = haptics::ControllerKind::ForceReflectingServo;
    run.duration_s = duration_s;
    run.hand = &hand;
  }
};

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double load = NAN;
  in >> load;
  return load;
}

// The loop's misses, in the result's key order.
const json::Fields<haptics::LoopStats> kMissFields = {
    TELENANO_JSON_MEMBERS(haptics::LoopStats, ticks, deadline_misses),
    json::field<haptics::LoopStats>("miss_fraction",
                                    [](const haptics::LoopStats& s) {
                                      return s.ticks ? double(s.deadline_misses) / double(s.ticks) : 0.0;
                                    }),
    TELENANO_JSON_MEMBERS(haptics::LoopStats, skipped_periods, watchdog_trips)};

}  // namespace

json::Value bench_tick(const BenchOptions& options) {
  // Sec. 6.7.1's touch (FRS, MD contact on Si) held in contact: the
  // operator presses 2 N (1 uN on the tip) for the whole run.
  TouchRun touch("ramp,peak_N=2,start_s=0.05,rise_s=0.2", options.quick ? 2.0 : 30.0);
  const physics::Params& params = touch.params;
  const haptics::ScenarioRun result = haptics::run_scenario(touch.setup, params, touch.run);
  std::vector<double> all, contact;
  for (const auto& r : result.records) {
    all.push_back(r.compute_s);
    if (r.contact) contact.push_back(r.compute_s);
  }
  // compute_s of a row is the previous tick's compute time; close enough for a distribution.
  const Percentiles p_all = percentiles(all), p_contact = percentiles(contact);
  json::Value out;
  out["contact_model"] = physics::contact_model_name(params.interaction.contact_model);
  out["ticks"] = all.size();
  out["ticks_in_contact"] = contact.size();
  out["median_s"] = p_contact.median;
  out["p99_s"] = p_contact.p99;
  out["max_s"] = p_contact.max;
  out["all_ticks_median_s"] = p_all.median;
  out["all_ticks_p99_s"] = p_all.p99;
  out["target_median_s"] = 10e-6;
  return out;
}

json::Value bench_realtime(const BenchOptions& options) {
  TouchRun touch("sine,peak_N=2,start_s=0.2,period_s=4", options.quick ? 2.0 : 60.0);
  haptics::ScenarioRunOptions& run = touch.run;
  run.rate_hz = 1000;
  run.realtime = true;
  // A core kept busy by a spinning thread at normal priority. Neither it
  // nor the loop is pinned: on this virtual machine a pinned loop thread
  // waits out its vCPU's preemptions (49 ms gaps, watchdog trips) where an
  // unpinned one moves to the other CPU (LoopConfig::cpu pins it if wanted).
  std::atomic<bool> stop{false};
  std::thread busy([&] {
    volatile double x = 1.0;
    while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
  });
  const double load_before = load_average_1min();
  const haptics::ScenarioRun result = haptics::run_scenario(touch.setup, touch.params, run);
  const double load_after = load_average_1min();
  stop = true;
  busy.join();
  const haptics::LoopStats& s = result.stats;
  std::vector<double> compute;
  for (const auto& r : result.records) compute.push_back(r.compute_s);
  json::Value out;
  out["scheduling"] = result.scheduling;
  out["rate_hz"] = s.rate_hz;
  out["duration_s"] = run.duration_s;
  json::put(out, s, kMissFields);
  out["p99_period_error_s"] = result.summary.p99_period_error_s;
  out["max_abs_period_error_s"] = s.max_abs_period_error_s;
  out["median_compute_s"] = result.summary.median_compute_s;
  out["p99_compute_s"] = percentiles(compute).p99;
  out["busy_threads"] = 1;
  out["load_average_1min_before"] = load_before;
  out["load_average_1min_after"] = load_after;
  out["hardware_threads"] = std::thread::hardware_concurrency();
  out["target_miss_fraction"] = 1e-3;
  return out;
}

}  // namespace telenano::app
