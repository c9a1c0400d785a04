// Benchmark: the dynamics the real-time loop and the force-curve command run.
//  - probe ticks at 1 kHz (stage + cantilever + electronics, MD contact
//    through its table), quasi-static and dynamic cantilever, in contact;
//  - the stage alone, one 1 ms tick (20 control ticks × 3 axes);
//  - a whole approach–retract curve of thesis-si-si (MD), both modes.
#include <string>

#include "app/bench/bench.hpp"
#include "app/edge/assets.hpp"
#include "physics/params/dynamics_params.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/force_curve.hpp"
#include "physics/probe/probe_simulator.hpp"
#include "physics/stage/piezo_stage.hpp"

namespace telenano::app {

namespace {

// Median and p99 of one 1 ms tick of the probe, pressing into the sample
// and holding (the reference ramps 0.6 µm + 20 nm over the first 0.3 s).
Percentiles probe_ticks(const physics::Params& p, physics::CantileverStepping stepping, int ticks) {
  physics::ProbeSimulatorOptions o;
  o.stepping = stepping;
  physics::ProbeSimulator probe(p, o);
  std::vector<double> samples;
  samples.reserve(ticks);
  for (int i = 0; i < ticks; ++i) {
    const double ref = std::min(1.0, i / 300.0) * (o.initial_gap_m + 20e-9);
    const double t0 = now_s();
    probe.step(1e-3, ref);
    samples.push_back(now_s() - t0);
    do_not_optimize(probe.truth().force_N);
  }
  return percentiles(samples);
}

}  // namespace

json::Value bench_dynamics(const BenchOptions& options) {
  const physics::Params p = physics::load_params(edge::preset_path("thesis-si-si"));
  json::Value out;
  const int ticks = options.quick ? 400 : 3000;

  const Percentiles qs = probe_ticks(p, physics::CantileverStepping::quasi_static, ticks);
  out["probe_tick_quasi_static_median_s"] = qs.median;
  out["probe_tick_quasi_static_p99_s"] = qs.p99;
  const Percentiles dy = probe_ticks(p, physics::CantileverStepping::dynamic, options.quick ? 400 : 1000);
  out["probe_tick_dynamic_median_s"] = dy.median;
  out["probe_tick_dynamic_p99_s"] = dy.p99;

  physics::PiezoStage stage(physics::piezo_stage_config(p));
  stage.reset(Eigen::Vector3d(50e-6, 50e-6, 50e-6));
  std::vector<double> st;
  for (int i = 0; i < ticks; ++i) {
    const double t0 = now_s();
    stage.step(1e-3, Eigen::Vector3d(50e-6, 50e-6, 50e-6 + 1e-9 * (i % 100)));
    st.push_back(now_s() - t0);
    do_not_optimize(stage.position_m()[2]);
  }
  out["stage_tick_1ms_median_s"] = percentiles(st).median;

  const physics::TipSampleLaw law(p, physics::ContactModelKind::md);
  for (const auto mode : {physics::ForceCurveMode::quasi_static, physics::ForceCurveMode::dynamic}) {
    const physics::ForceCurveOptions o = physics::force_curve_options(p, mode);
    const double t0 = now_s();
    const physics::ForceCurve c = physics::simulate_force_curve(physics::cantilever_mode(p), law, o);
    const double wall = now_s() - t0;
    const std::string name = mode == physics::ForceCurveMode::dynamic ? "dynamic" : "quasi_static";
    out["force_curve_" + name + "_s"] = wall;
    out["force_curve_" + name + "_points"] = c.points.size();
    if (mode == physics::ForceCurveMode::dynamic)
      out["force_curve_dynamic_realtime_ratio"] = c.points.back().t_s / wall;
  }
  return out;
}

}  // namespace telenano::app
