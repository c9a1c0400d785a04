#include "haptics/link/link_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "haptics/devices/operators.hpp"
#include "haptics/link/linked_slave.hpp"
#include "haptics/session/teleoperator.hpp"
#include "physics/core/error.hpp"

namespace telenano::link {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

haptics::ScenarioRunOptions run_options(const haptics::ScenarioSetup& setup, haptics::Operator* hand) {
  haptics::ScenarioRunOptions o;
  o.controller = setup.controller;
  o.duration_s = setup.duration_s;
  o.hand = hand;
  return o;
}

std::unique_ptr<haptics::ScriptedOperator> scenario_operator(const haptics::ScenarioSetup& setup) {
  const std::string prefix = "builtin:";
  return std::make_unique<haptics::ScriptedOperator>(
      haptics::parse_builtin_profile(setup.default_operator.substr(prefix.size()), haptics::BuiltinProfile{}));
}

// rms of x minus its centred moving average over `half` samples each side.
double high_passed_rms(const std::vector<double>& x, std::size_t from, std::size_t to, std::size_t half) {
  if (to <= from || x.empty()) return 0.0;
  double sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = from; i < to; ++i) {
    const std::size_t a = i > half ? i - half : 0, b = std::min(x.size() - 1, i + half);
    double mean = 0;
    for (std::size_t j = a; j <= b; ++j) mean += x[j];
    mean /= double(b - a + 1);
    sum2 += (x[i] - mean) * (x[i] - mean);
    ++n;
  }
  return std::sqrt(sum2 / double(n));
}
}  // namespace

SchemeParams scenario_scheme_params(const haptics::ScenarioSetup& setup, Scheme scheme) {
  SchemeParams p;
  p.scheme = scheme;
  p.alpha_p = setup.scaling.alpha_p;
  p.alpha_f = setup.scaling.alpha_f;
  // The wave impedance as the operator feels it in free motion: of the
  // order of the master's own damping as the controller leaves it (FRS:
  // the arm's b_m / (1 + K_f); VI: B_v / (1 + K_f)). Both controllers feed
  // the felt force back with the gain (1 + K_f) (Eq. 5.9, 5.12), so the
  // wave damping b acts as (1 + K_f) b on the master, explicitly (one tick
  // late): divided by (1 + K_f) it adds B_v to the virtual mass, well
  // inside the explicit bound 2 M_v / dt (VI, touch-mica: B_v = 20 N s/m
  // against 200 N s/m), where b = B_v itself went unstable (21 B_v dt /
  // M_v = 4.2 > 2).
  if (setup.controller == haptics::ControllerKind::VirtualImpedance)
    p.wave_impedance_N_s_per_m = setup.vi.B_v_N_s_per_m / (1 + setup.vi.K_f);
  else
    p.wave_impedance_N_s_per_m = setup.master.damping_N_s_per_m() / (1 + setup.frs.K_f);
  return p;
}

SlaveSafetySettings scenario_slave_safety(const haptics::ScenarioSetup& setup) {
  SlaveSafetySettings s;
  s.force_limit_N = setup.safety.slave_force_limit_N;
  return s;
}

LocalModel scenario_local_model(const haptics::ScenarioSetup& setup, const physics::Params& params,
                                core::HeightMap& surface) {
  LocalModel m;
  m.params = &params;
  m.options = haptics::scenario_slave_options(setup, params, surface);
  // The sweep goes to the force the operator's script asks for (its peak over alpha_f).
  const haptics::BuiltinProfile profile =
      haptics::parse_builtin_profile(setup.default_operator.substr(8), haptics::BuiltinProfile{});
  m.probe_force_N = std::abs(profile.peak_N) / setup.scaling.alpha_f;
  return m;
}

LinkReference run_reference(const haptics::ScenarioSetup& setup, const physics::Params& params) {
  auto hand = scenario_operator(setup);
  LinkReference ref;
  ref.records = haptics::run_scenario(setup, params, run_options(setup, hand.get())).records;
  return ref;
}

LinkCellResult run_link_cell(const haptics::ScenarioSetup& setup, const physics::Params& params,
                             const LinkCellOptions& o, const LinkReference& reference) {
  core::HeightMap surface, model_surface;
  haptics::NanoSimulatorSlave remote(params, haptics::scenario_slave_options(setup, params, surface));
  LinkedSlaveConfig config;
  config.scheme = o.scheme_params;
  config.scheme.scheme = o.scheme;
  config.scheme.alpha_p = setup.scaling.alpha_p;
  config.scheme.alpha_f = setup.scaling.alpha_f;
  config.emulator.delay_s = o.rtt_s / 2;
  config.emulator.jitter_s = o.jitter_s;
  config.emulator.loss = o.loss;
  config.emulator.seed = o.seed;
  config.safety = scenario_slave_safety(setup);
  LocalModel model;
  if (o.scheme == Scheme::model_mediated) {
    model = scenario_local_model(setup, params, model_surface);
    config.model = &model;
  }
  LinkedSlave linked(remote, config);
  const auto ticks = static_cast<std::size_t>(std::llround(setup.duration_s * 1000)) + 16;
  std::vector<LinkedTick> trace_ticks(ticks);
  LinkedTrace trace{trace_ticks.data(), ticks, 0};
  linked.set_trace(&trace);

  auto hand = scenario_operator(setup);
  haptics::ScenarioRunOptions ro = run_options(setup, hand.get());
  ro.slave = &linked;
  ro.attach = [&](haptics::Teleoperator& t) { linked.watch_master(&t.last_record()); };
  const auto wall0 = std::chrono::steady_clock::now();
  haptics::ScenarioRun run = haptics::run_scenario(setup, params, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  LinkCellResult r;
  r.scenario = setup.name;
  r.scheme = scheme_name(o.scheme);
  r.rtt_s = o.rtt_s, r.loss = o.loss;
  r.force_limit_N = config.safety.force_limit_N;
  const std::size_t n = std::min(run.records.size(), trace.count);
  r.ticks = n;
  r.compute_per_tick_s = n ? wall / double(n) : 0.0;
  if (n < 10) throw InputError("link cell: the run is too short");
  const double a_p = setup.scaling.alpha_p, a_f = setup.scaling.alpha_f, dt = 1e-3;
  const auto lag = static_cast<std::size_t>(std::llround(o.rtt_s / 2 / dt));  // the one-way delay in ticks

  // What the slave really did, in the master's log rows (for the thesis' summary).
  std::vector<haptics::TeleopRecord> real(run.records.begin(), run.records.begin() + long(n));
  const double z0 = trace_ticks[0].z_reference_m, stage0 = trace_ticks[0].stage_z_m;
  std::vector<double> felt_force(n);
  double e_master = 0, e_net = 0, drift_sum = 0, rtt_sum = 0;
  std::size_t drift_n = 0, rtt_n = 0;
  r.master_energy_min_J = r.network_energy_min_J = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const LinkedTick& k = trace_ticks[i];
    real[i].slave_x_m = k.stage_z_m - stage0;
    real[i].slave_F_N = k.measured_force_N;
    real[i].alpha_f_slave_F_N = a_f * k.measured_force_N;
    real[i].contact = k.contact;
    felt_force[i] = a_f * k.measured_force_N;
    r.max_felt_N = std::max(r.max_felt_N, a_f * run.records[i].slave_F_N);
    r.max_slave_force_N = std::max(r.max_slave_force_N, k.true_force_N);
    r.slave_faults |= k.slave_faults;
    if (k.rtt_s >= 0) rtt_sum += k.rtt_s, ++rtt_n;
    if (i > 0) {
      // Energy observers (master units): operator port F_m v_m, minus the
      // slave port (alpha_f/alpha_p) F dz/dt, with the force the controller
      // was shown (master observer) or the real slave's (network).
      const double v_m = (run.records[i].master_x_m - run.records[i - 1].master_x_m) / dt;
      const double op = run.records[i].master_F_N * v_m * dt;
      e_master += op - (a_f / a_p) * run.records[i - 1].slave_F_N * (k.z_command_m - trace_ticks[i - 1].z_command_m);
      e_net += op - (a_f / a_p) * k.measured_force_N * (k.z_reference_m - trace_ticks[i - 1].z_reference_m);
      r.master_energy_min_J = std::min(r.master_energy_min_J, e_master);
      r.network_energy_min_J = std::min(r.network_energy_min_J, e_net);
    }
    // Drift: the stage against the command as it reached the slave (the
    // command of one one-way delay earlier), so that a moving command's
    // transport lag (v D) is not counted as drift.
    if (i >= n - n / 10 && i >= lag)
      drift_sum += (k.stage_z_m - stage0) - (trace_ticks[i - lag].z_command_m - z0), ++drift_n;
  }
  r.drift_m = drift_n ? drift_sum / double(drift_n) : 0.0;
  r.mean_rtt_s = rtt_n ? rtt_sum / double(rtt_n) : kNaN;
  r.force_limit_ticks = linked.slave_end().stats().force_limit_ticks;
  r.within_limit = r.max_slave_force_N <= r.force_limit_N;
  const haptics::ScenarioSummary s = haptics::summarize(real, setup.scaling, setup.master.position_resolution_m);
  r.contact_time_s = s.contact_time_s;
  r.contact = std::isfinite(s.contact_time_s);
  r.steady_force_ratio = s.steady_force_ratio;
  r.steady_position_ratio = s.steady_position_ratio;
  // Against the undelayed run, tick by tick.
  const std::size_t m = std::min(n, reference.records.size());
  double e2 = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double e = felt_force[i] - reference.records[i].alpha_f_slave_F_N;
    e2 += e * e;
  }
  r.rms_force_error_N = m ? std::sqrt(e2 / double(m)) : kNaN;
  // Oscillation: the force above ~5 Hz (minus its centred 100 ms mean),
  // middle third against last third; growing when the last is 1.5 times the
  // middle and more than 5 % of the largest force.
  double peak = 0;
  for (double f : felt_force) peak = std::max(peak, std::abs(f));
  const double a1 = high_passed_rms(felt_force, n / 3, 2 * n / 3, 50), a2 = high_passed_rms(felt_force, 2 * n / 3, n, 50);
  r.oscillation_N = a2;
  r.growing_oscillation = a2 > 1.5 * a1 && a2 > 0.05 * peak;
  const double threshold = setup.safety.passivity_threshold_J;
  r.stable = !r.growing_oscillation && r.master_energy_min_J > -threshold && r.network_energy_min_J > -threshold;
  return r;
}

}  // namespace telenano::link
