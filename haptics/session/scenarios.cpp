#include "haptics/session/scenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "haptics/loop/fixed_rate_loop.hpp"
#include "haptics/session/tactile_surface.hpp"
#include "haptics/session/teleoperator.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double x) { return json::format_number(x); }

// The travel the master needs for a slave excursion, and whether the
// Table 4.1 device has it.
void check_travel(ScenarioSetup& s, double slave_excursion_m) {
  const double needed = slave_excursion_m / s.scaling.alpha_p;
  const double range = s.master.max_position_m - s.master.min_position_m;
  if (needed <= 0.5 * range) return;
  s.master.end_stops = false;
  s.notes.push_back("alpha_p = " + fmt(s.scaling.alpha_p) + " maps " + fmt(slave_excursion_m) + " m of slave motion to " +
                    fmt(needed) + " m of master travel, beyond the " + fmt(range) +
                    " m of the Table 4.1 device: the virtual device runs without its end stops");
}
}  // namespace

NanoSimulatorOptions scenario_slave_options(const ScenarioSetup& setup, const physics::Params& params,
                                            core::HeightMap& surface) {
  NanoSimulatorOptions sim;
  sim.initial_gap_m = setup.initial_gap_m;
  sim.contact_model = params.interaction.contact_model;
  sim.preload_N = setup.preload_N;
  if (setup.tactile) {
    surface = reachable_surface(setup.sample, params.tip.radius_m, params.tip.half_angle_deg);
    sim.surface = &surface;
    sim.x0_m = setup.scan_x0_m, sim.y0_m = setup.scan_y_m;
  }
  return sim;
}

const char* scenario_names() { return "touch-si|touch-mica|tactile-grating|tactile-qdots"; }

ScenarioSetup scenario_setup(const std::string& name) {
  ScenarioSetup s;
  s.name = name;
  if (name == "touch-si") {
    // Sec. 6.7.1 (Fig. 6.17): FRS, K_f = 2, H = 0.6 um, alpha_p = 4e-3, alpha_f = 2e6.
    s.preset = "thesis-6.7.1";
    s.controller = ControllerKind::ForceReflectingServo;
    s.scaling = {4e-3, 2e6};
    s.frs = {10, 0, 2, true};
    s.vi = {0.1, 20, 0, 2};
    s.initial_gap_m = 0.6e-6;
    // Push (2 N ~ 1 uN on the tip), then pull back through the pull-off.
    s.default_operator = "builtin:sine,peak_N=2,start_s=0.5,period_s=4";
    s.duration_s = 3.5;
    s.safety.slave_force_limit_N = 2.64e-6;  // 10 V k_c S
    // One 0.004 cm step of the master's sensor is 160 nm of slave motion at
    // alpha_p = 4e-3, 1.3 uN on k_c = 8 N/m, 2.6 N on the finger: with it the
    // touch is a limit cycle of one sensor count. The scenario reads the
    // virtual arm exactly (--master-resolution-m 4e-5 restores the step).
    s.master.position_resolution_m = 0;
    s.notes.push_back("master position read exactly: the 0.004 cm sensor step is 160 nm of slave motion here and "
                      "makes a limit cycle (--master-resolution-m 4e-5; docs/haptics.md)");
    s.notes.push_back("K_p = 10 (not given in Sec. 6.7.1), 5.15's slave law at its fixed point for the closed-loop stage; "
                      "5.16 predicts x_s/(alpha_p x_m) = K_p/(1+K_p) = 0.909");
  } else if (name == "touch-mica") {
    // Fig. 6.18: VI with M_v = 0.1 kg, B_v = 20 N s/m, K_v = 0, K_f = 20,
    // alpha_p = 15e-9, alpha_f = 1e8, initial gap 10 nm, Table 6.2's model.
    s.preset = "thesis-table-6.2";
    s.controller = ControllerKind::VirtualImpedance;
    s.scaling = {15e-9, 1e8};
    s.vi = {0.1, 20, 0, 20};
    s.frs = {10, 0, 20, true};
    s.initial_gap_m = 10e-9;
    s.curve_gap_max_m = 12e-9;
    s.default_operator = "builtin:press-hold-release,peak_N=1,start_s=0.8,rise_s=0.5,hold_s=3,fall_s=0.3";
    s.duration_s = 6;
    s.safety.slave_force_limit_N = 10 * 40 * 0.033e-6;
    // The Nano Simulator of Fig. 6.18 is the model of Table 6.2. At
    // alpha_f = 1e8 and k_c = 40 N/m one nanometre of stage motion is 4 N on
    // the finger, so the stage must be ideal: the closed-loop stage (10 nm
    // LVDT steps, 20 nm noise) or the open-loop one (1 nm steps, 4 %
    // hysteresis, creep, drift) turn the touch into a limit cycle; and 50 mV
    // of deflection noise (66 nN) would swamp ~10 nN of signal: 5 mV here.
    s.preset_overrides =
        "stage_control=open-loop,stage_open_loop_resolution_m=0,stage_drift_m_per_s=0,"
        "stage_hysteresis_open_loop_fraction=0,stage_creep_per_decade=0,deflection_noise_pp_V=0.005";
    s.notes.push_back("an ideal z stage (Eq. 5.8 dynamics only: open loop, continuous, no hysteresis, creep or drift) "
                      "and 5 mV deflection noise: see docs/haptics.md");
    check_travel(s, s.initial_gap_m);
    // The device must also be quick enough to follow x_mr (~1 m/s in free space).
    s.master.amplifier_limit_V = 1e4;
    s.notes.push_back("the virtual device's amplifier limit is raised so that it can follow x_mr (about 1 m/s before contact)");
  } else if (name == "tactile-grating" || name == "tactile-qdots") {
    // Sec. 6.7.2: FRS, alpha_p = 1e-6, alpha_f = 1e6, K_f = 10; the tip is
    // first put in contact, then the sample moves under it.
    s.preset = "thesis-6.7.1";
    s.controller = ControllerKind::ForceReflectingServo;
    s.scaling = {1e-6, 1e6};
    s.frs = {10, 0, 10, true};
    s.vi = {0.1, 20, 0, 10};
    s.initial_gap_m = 1e-9;
    s.tactile = true;
    s.safety.slave_force_limit_N = 2.64e-6;
    if (name == "tactile-grating") {
      s.sample = physics::default_spec(physics::SampleKind::grating);
      s.sample.xreal_m = 8e-6, s.sample.yreal_m = 2e-6, s.sample.xres = 800, s.sample.yres = 8;
      s.sample.grating_pitch_m = 2e-6;
      s.sample.grating_step_m = 20e-9;
      s.scan_x0_m = 1e-6, s.scan_x1_m = 7e-6, s.scan_y_m = 1e-6;
      s.scan_speed_m_per_s = 1.3e-6;  // Eq. 5.6: 1 um lines at f_m = 1.32 Hz
      s.notes.push_back("grating of 20 nm steps (2 um pitch), not Fig. 6.19's 480 nm: with alpha_p = 1e-6 the master's "
                        "20 mm span 20 nm of height, and 480 nm on k_c = 8 N/m would saturate the deflection");
    } else {
      s.sample = physics::default_spec(physics::SampleKind::qdots);
      s.sample.count = 0;
      s.sample.placements = {{35e-9, 75e-9, 6e-9}, {75e-9, 75e-9, 6e-9}, {115e-9, 75e-9, 6e-9}};
      s.scan_x0_m = 10e-9, s.scan_x1_m = 140e-9, s.scan_y_m = 75e-9;
      s.scan_speed_m_per_s = 26e-9;  // Eq. 5.6: 20 nm dots at f_m = 1.32 Hz
      s.notes.push_back("three 12 nm InAs dots (4 nm high) on a line, scanned at the Eq. 5.6 limit");
    }
    // The operator holds 0.2 N from the start, the tip already pressing with
    // 0.2 N / alpha_f = 0.2 uN (the approach is done before, Sec. 6.7.2).
    s.preload_N = 0.2 / s.scaling.alpha_f;
    s.default_operator = "builtin:ramp,peak_N=0.2,start_s=0,rise_s=0.001";
    s.scan_start_s = 0.5;
    s.duration_s = s.scan_start_s + (s.scan_x1_m - s.scan_x0_m) / s.scan_speed_m_per_s + 0.5;
    check_travel(s, s.sample.kind == physics::SampleKind::grating ? s.sample.grating_step_m : 4e-9);
  } else {
    throw InputError("unknown scenario '" + name + "' (expected " + scenario_names() + ")");
  }
  return s;
}

// ---- Summary ------------------------------------------------------------------

ScenarioSummary summarize(const std::vector<TeleopRecord>& rec, const LinearScaling& scaling, double master_resolution_m) {
  ScenarioSummary s;
  s.fault_ticks.assign(kFaultKinds, 0);
  s.contact_time_s = kNaN;
  s.steady_force_ratio = s.steady_position_ratio = kNaN;
  s.steady_window_start_s = s.steady_window_end_s = kNaN;
  std::size_t first_contact = rec.size();
  double max_F = 0, max_x = 0;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const TeleopRecord& r = rec[i];
    if (r.contact && first_contact == rec.size()) first_contact = i;
    for (std::size_t k = 0; k < kFaultKinds; ++k)
      if (r.fault & (1u << k)) ++s.fault_ticks[k];
    max_F = std::max(max_F, std::abs(r.master_F_N));
    max_x = std::max(max_x, std::abs(r.master_x_m));
  }
  s.max_F_m_N = max_F;
  if (first_contact == rec.size()) return s;
  s.contact_time_s = rec[first_contact].t_s;
  // Errors between master and scaled slave after contact.
  double sum_x = 0, sum_f = 0;
  for (std::size_t i = first_contact; i < rec.size(); ++i) {
    const double ex = rec[i].slave_x_m - scaling.alpha_p * rec[i].master_x_m;
    const double ef = rec[i].master_F_N - scaling.alpha_f * rec[i].slave_F_N;
    sum_x += ex * ex, sum_f += ef * ef;
  }
  const double n = double(rec.size() - first_contact);
  s.rms_position_error_m = std::sqrt(sum_x / n);
  s.rms_force_error_N = std::sqrt(sum_f / n);
  // Steady state in contact: ticks whose centred 100 ms window is in
  // contact, with the operator force varying by less than 2 % of its largest
  // magnitude (and not near zero: a hold, not a rest) and the master
  // position by less than 2 % of its largest excursion or two sensor steps.
  // The ratios are the means over the longest such stretch, leaving out its
  // first 30 % (transients) and last 10 % (the next change coming).
  if (rec.size() < 3) return s;
  const double dt = (rec.back().t_s - rec.front().t_s) / double(rec.size() - 1);
  const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.05 / dt)));
  const double x_tolerance = std::max(0.02 * max_x, 2.0 * master_resolution_m);
  std::size_t best_begin = 0, best_length = 0, run_begin = 0, run_length = 0;
  for (std::size_t c = first_contact + half; c + half < rec.size(); ++c) {
    double f_lo = 1e300, f_hi = -1e300, x_lo = 1e300, x_hi = -1e300, f_sum = 0;
    bool steady = true;
    for (std::size_t i = c - half; i <= c + half && steady; ++i) {
      steady = rec[i].contact;
      f_lo = std::min(f_lo, rec[i].master_F_N), f_hi = std::max(f_hi, rec[i].master_F_N), f_sum += rec[i].master_F_N;
      x_lo = std::min(x_lo, rec[i].master_x_m), x_hi = std::max(x_hi, rec[i].master_x_m);
    }
    steady = steady && f_hi - f_lo <= 0.02 * max_F && x_hi - x_lo <= x_tolerance &&
             std::abs(f_sum) >= 0.05 * max_F * double(2 * half + 1);
    if (!steady) {
      run_length = 0;
      continue;
    }
    if (run_length++ == 0) run_begin = c;
    if (run_length > best_length) best_begin = run_begin, best_length = run_length;
  }
  if (best_length == 0) return s;
  const std::size_t begin = best_begin + (best_length * 3) / 10, end = best_begin + best_length - best_length / 10;
  double F_m = 0, F_s = 0, x_m = 0, x_s = 0;
  for (std::size_t i = begin; i < end; ++i) F_m += rec[i].master_F_N, F_s += rec[i].slave_F_N, x_m += rec[i].master_x_m, x_s += rec[i].slave_x_m;
  s.steady_force_ratio = F_m / (scaling.alpha_f * F_s);
  s.steady_position_ratio = x_s / (scaling.alpha_p * x_m);
  s.steady_window_start_s = rec[begin].t_s;
  s.steady_window_end_s = rec[end - 1].t_s;
  return s;
}

// ---- Run --------------------------------------------------------------------------

namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5))];
}
}  // namespace

ScenarioRun run_scenario(const ScenarioSetup& setup, const physics::Params& params, const ScenarioRunOptions& opt) {
  if (!(opt.duration_s > 0 && opt.duration_s <= 600)) throw InputError("--duration-s must be in (0, 600] s");
  ScenarioRun run;
  run.warnings = setup.notes;

  // The slave: the scenario's Nano Simulator unless another one is given.
  core::HeightMap reachable;
  const NanoSimulatorOptions sim = scenario_slave_options(setup, params, reachable);
  std::unique_ptr<NanoSimulatorSlave> own;
  SlaveDevice* slave_ptr = opt.slave;
  if (!slave_ptr) {
    own = std::make_unique<NanoSimulatorSlave>(params, sim);
    slave_ptr = own.get();
  }
  SlaveDevice& slave = *slave_ptr;
  run.realtime = opt.realtime || !slave.specs().simulated;
  if (run.realtime && !opt.realtime) run.warnings.push_back("the slave runs in real time: the loop ran on the wall clock");
  if (opt.approach) {
    ProcedureClock clock(slave, 1.0 / opt.rate_hz);
    clock.set_stop_flag(opt.stop);
    run.approach = approach_surface(slave, clock, *opt.approach, opt.limits, setup.initial_gap_m, setup.preload_N);
  }
  VirtualMasterDevice master(setup.master, opt.hand);
  std::unique_ptr<Controller> controller;
  if (opt.controller == ControllerKind::VirtualImpedance)
    controller = std::make_unique<VirtualImpedanceController>(setup.vi, setup.scaling);
  else
    controller = std::make_unique<ForceReflectingServoController>(setup.frs, setup.scaling);
  TeleopConfig config;
  config.safety = setup.safety;
  Teleoperator teleop(master, slave, *controller, config);
  if (opt.attach) opt.attach(teleop);
  if (setup.tactile) {
    ScanPath path;
    path.enabled = true;
    path.x0_m = setup.scan_x0_m, path.y0_m = setup.scan_y_m;
    path.vx_m_per_s = setup.scan_speed_m_per_s;
    path.t_start_s = setup.scan_start_s;
    path.t_end_s = setup.scan_start_s + (setup.scan_x1_m - setup.scan_x0_m) / setup.scan_speed_m_per_s;
    teleop.set_scan_path(path);
  }
  auto records = std::make_unique<RecordQueue>();
  teleop.set_record_queue(records.get());
  LoopConfig loop_config;
  loop_config.rate_hz = opt.rate_hz;
  loop_config.cpu = opt.cpu;
  loop_config.watchdog_periods = opt.watchdog_periods;
  FixedRateLoop loop(teleop, loop_config);  // validates the rate
  const auto ticks = static_cast<std::uint64_t>(std::llround(opt.duration_s * opt.rate_hz));
  run.records.reserve(ticks + 16);
  std::vector<double> period_errors(ticks + 16), computes(ticks + 16);
  TimingLog timing{period_errors.data(), computes.data(), ticks + 16, 0, 0};
  loop.set_timing_log(&timing);
  auto drain = [&] {
    for (TeleopRecord r; records->pop(r);) run.records.push_back(r);
  };
  slave.begin_loop();
  if (run.realtime) {
    // The loop thread runs; this thread drains the log and stops it on time.
    loop.start();
    run.scheduling = loop.scheduling();
    while (loop.ticks_done() < ticks && !(opt.stop && opt.stop->load())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      drain();
    }
    loop.stop();
  } else {
    run.scheduling = "simulated clock";
    for (std::uint64_t done = 0; done < ticks;) {
      const std::uint64_t n = std::min<std::uint64_t>(ticks - done, RecordQueue::capacity() / 2);
      loop.run_simulated(n);
      done += n;
      drain();
    }
  }
  drain();
  if (run.records.size() > ticks) run.records.resize(ticks);
  if (run.records.size() < ticks)
    run.warnings.push_back("stopped early by SIGINT/SIGTERM after " + fmt(double(run.records.size()) / opt.rate_hz) +
                           " s; the slave was left safe");
  run.dropped_records = teleop.dropped_records();
  run.stats = loop.stats();
  run.summary = summarize(run.records, setup.scaling, setup.master.position_resolution_m);
  run.summary.rate_hz = opt.rate_hz;
  run.summary.deadline_misses = run.stats.deadline_misses;
  std::vector<double> abs_errors(period_errors.begin(), period_errors.begin() + timing.period_count);
  for (double& e : abs_errors) e = std::abs(e);
  run.summary.p99_period_error_s = percentile(abs_errors, 0.99);
  run.summary.median_compute_s =
      percentile(std::vector<double>(computes.begin(), computes.begin() + timing.compute_count), 0.5);
  if (run.dropped_records) run.warnings.push_back(std::to_string(run.dropped_records) + " log rows were dropped");
  return run;
}

}  // namespace telenano::haptics
