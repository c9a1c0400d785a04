// `telenano teleop`: the thesis' teleoperation experiments headless
// (haptics/session/scenarios.hpp): a log CSV, a JSON summary, optionally a plot.
#include <cmath>
#include <iostream>
#include <memory>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/cli/stop_signals.hpp"
#include "app/cli/teleop_options.hpp"
#include "app/cli/teleop_push3d.hpp"
#include "app/cli/link_cli.hpp"
#include "app/cli/scenario_slave.hpp"
#include "app/edge/assets.hpp"
#include "app/edge/line_plot.hpp"
#include "haptics/session/recording.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/session/teleoperator.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {

using haptics::TeleopRecord;

// The operator: "builtin:NAME[,key=value...]" (the scenario's own shape and
// force level fill in what is not given) or a CSV file of t_s,F_N.
std::unique_ptr<haptics::ScriptedOperator> make_operator(const std::string& spec, const std::string& scenario_default) {
  const std::string prefix = "builtin:";
  const haptics::BuiltinProfile defaults =
      haptics::parse_builtin_profile(scenario_default.substr(prefix.size()), haptics::BuiltinProfile{});
  if (spec.rfind(prefix, 0) == 0) {
    std::string rest = spec.substr(prefix.size());
    // A different shape starts from the scenario's force level and start time only.
    haptics::BuiltinProfile base = defaults;
    const std::string name = rest.substr(0, rest.find(','));
    if (name != haptics::shape_name(defaults.shape)) {
      base = haptics::BuiltinProfile{};
      base.peak_N = defaults.peak_N;
      base.start_s = defaults.start_s;
    }
    return std::make_unique<haptics::ScriptedOperator>(haptics::parse_builtin_profile(rest, base));
  }
  return std::make_unique<haptics::ScriptedOperator>(haptics::read_operator_csv(spec));
}

void write_log_csv(const std::string& path, const std::vector<TeleopRecord>& rows) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  out << "t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,alpha_f_F_s_N,tau_m,fault\n";
  for (const TeleopRecord& r : rows)
    out << json::format_number(r.t_s) << ',' << json::format_number(r.master_x_m) << ',' << json::format_number(r.master_F_N) << ','
        << json::format_number(r.slave_x_m) << ',' << json::format_number(r.slave_F_N) << ','
        << json::format_number(r.alpha_p_master_x_m) << ',' << json::format_number(r.alpha_f_slave_F_N) << ','
        << json::format_number(r.master_tau_N) << ',' << r.fault << '\n';
  file.commit();
}

// The figures of Figs. 6.17-6.19, from the log.
void write_plot(const std::string& path, const haptics::ScenarioSetup& setup, haptics::ControllerKind controller,
                const std::vector<TeleopRecord>& rows) {
  auto column = [&](auto get) {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(get(r));
    return v;
  };
  const auto t = column([](const TeleopRecord& r) { return r.t_s; });
  const unsigned master = 0xd62728, slave = 0x1f77b4, extra = 0x2ca02c;
  edge::PlotPanel forces{"forces: operator F_m (dashed) and scaled slave alpha_f F_s (solid)", "t [s]", "[N]",
                   {{t, column([](const TeleopRecord& r) { return r.master_F_N; }), "F_m", master, true},
                    {t, column([](const TeleopRecord& r) { return r.alpha_f_slave_F_N; }), "alpha_f F_s", slave}}};
  const double pos_scale = setup.tactile || setup.name == "touch-mica" ? 1e9 : 1e6;
  const char* pos_unit = pos_scale == 1e9 ? "[nm]" : "[um]";
  edge::PlotPanel positions{"positions: scaled master alpha_p x_m (dashed) and slave x_s (solid)", "t [s]", pos_unit,
                      {{t, column([&](const TeleopRecord& r) { return r.alpha_p_master_x_m * pos_scale; }), "alpha_p x_m",
                        master, true},
                       {t, column([&](const TeleopRecord& r) { return r.slave_x_m * pos_scale; }), "x_s", slave}}};
  std::vector<edge::PlotPanel> panels;
  if (setup.tactile) {
    edge::PlotSeries surface{column([](const TeleopRecord& r) { return r.tip_x_m * 1e6; }),
                       column([](const TeleopRecord& r) { return r.surface_height_m * 1e9; }), "sample height", extra};
    edge::PlotSeries felt{surface.x, column([](const TeleopRecord& r) { return r.alpha_f_slave_F_N; }), "alpha_f F_s [N]", slave};
    edge::PlotSeries xm{surface.x, column([](const TeleopRecord& r) { return r.alpha_p_master_x_m * 1e9; }), "alpha_p x_m", master,
                  true};
    edge::PlotSeries xs{surface.x, column([](const TeleopRecord& r) { return r.stage_z_m * 1e9; }), "stage z", slave};
    panels.push_back({"along the scan: heights", "tip x [um]", "[nm]",
                      {surface, xm, xs}});
    panels.push_back({"along the scan: force felt", "tip x [um]", "[N]", {felt}});
    panels.push_back(forces);
  } else {
    if (controller == haptics::ControllerKind::VirtualImpedance) {
      panels.push_back(forces);
      panels.push_back({"master: VI reference x_mr (dashed) and arm position x_m (solid)", "t [s]", "[mm]",
                        {{t, column([](const TeleopRecord& r) { return r.master_x_ref_m * 1e3; }), "x_mr", master, true},
                         {t, column([](const TeleopRecord& r) { return r.master_x_m * 1e3; }), "x_m", slave}}});
    } else {
      panels.push_back(positions);
      panels.push_back(forces);
    }
    const double gap_max = setup.curve_gap_max_m;
    edge::PlotSeries curve{column([&](const TeleopRecord& r) { return r.gap_m <= gap_max ? r.gap_m * 1e9 : NAN; }),
                     column([](const TeleopRecord& r) { return r.slave_F_N * 1e9; }), "F_s(h)", slave};
    curve.points = true;
    panels.push_back({"slave force against the tip-sample gap h", "h [nm]", "F_s [nN]", {curve}});
  }
  edge::write_plot_png(path, panels);
}

// The members of the JSON summary, in its order (docs/haptics.md).
using haptics::ScenarioSummary;
const json::Fields<ScenarioSummary> kSummaryFields = {
    json::field_or_null("contact_time_s", &ScenarioSummary::contact_time_s),
    TELENANO_JSON_MEMBERS(ScenarioSummary, rms_position_error_m, rms_force_error_N),
    json::field_or_null("steady_force_ratio", &ScenarioSummary::steady_force_ratio),
    json::field_or_null("steady_position_ratio", &ScenarioSummary::steady_position_ratio),
    TELENANO_JSON_MEMBERS(ScenarioSummary, max_F_m_N)};
const json::Fields<haptics::ApproachResult> kApproachFields = {
    TELENANO_JSON_MEMBERS(haptics::ApproachResult, contact_z_m, baseline_V, travel_m, time_s)};
// The session recording of the run (haptics/session/recording.hpp): at the
// master's end across the link (what the operator felt, with the link's
// delay per sample), the only end otherwise.
void write_recording(const std::string& path, const haptics::ScenarioSetup& setup, const std::string& controller,
                     const NetSession* net, const std::vector<TeleopRecord>& rows) {
  json::Value meta;
  meta["mode"] = "teleop";
  meta["end"] = net ? "master" : "single-process";
  meta["scenario"] = setup.name;
  meta["preset"] = setup.preset;
  meta["controller"] = controller;
  if (net) {
    meta["server"] = net->server.host + ":" + std::to_string(net->server.port);
    meta["scheme"] = link::scheme_name(net->scheme);
  }
  haptics::RecordingWriter writer(path, meta);
  for (const TeleopRecord& r : rows) writer.add_sample(r);
  writer.close();
}

}  // namespace

int cmd_teleop(const Argv& argv) {
  Args args("telenano teleop",
            "--scenario touch-si|touch-mica|tactile-grating|tactile-qdots|push-3d --controller vi|frs "
            "[--operator builtin:NAME|FILE.csv] [--duration-s T] [--rate-hz R] [--realtime] [--slave S] -o log.csv",
            "Scaled bilateral teleoperation of the Nano Simulator with the virtual linear-motor master and a\n"
            "scripted operator (thesis Sec. 6.7). Writes the log (t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,\n"
            "alpha_f_F_s_N,tau_m,fault; one row per tick) and prints a JSON summary: contact time, rms errors\n"
            "between master and scaled slave after contact, steady-state ratios F_m/(alpha_f F_s) and\n"
            "x_s/(alpha_p x_m) (1 is the ideal response, Eq. 5.11), faults and loop timing.\n"
            "Built-in operators: press-hold-release, ramp, sine, with key=value overrides of peak_N, start_s,\n"
            "rise_s, hold_s, fall_s, period_s, offset_N (e.g. builtin:sine,peak_N=1).\n"
            "With --slave other than sim (docs/rig.md) the slave is first approached to the scenario's gap (or\n"
            "preload), a slave that is not simulated runs on the wall clock, and the JSON gains \"slave\": its\n"
            "kind, link rate and latency (median, p99), faults and the soft limit the approach set.\n"
            "push-3d (issue 17): the virtual 3-DOF master (three linear-motor arms) pushing a particle with the\n"
            "pushing model moved in x, y, z, a controller per axis; its log has per-axis columns (x_m_m,y_m_m,\n"
            "z_m_m,F_m_x_N,...,F_s_z_N; docs/haptics.md) and its JSON the contact, the particle's push\n"
            "(pushed_m) and force_ratios / position_ratios per axis (F_m/F_s = alpha_f, x_s/x_m = alpha_p ideally).");
  args.option("--scenario", "NAME", "touch-si | touch-mica | tactile-grating | tactile-qdots | push-3d")
      .option("--controller", "vi|frs", "teleoperation controller (default: the scenario's, FRS or VI as in the thesis)")
      .option("--operator", "SPEC", "builtin:NAME[,key=value...] or a CSV file with columns t_s,F_N (default: the scenario's)")
      .option("--duration-s", "T", "simulated time [s] (default: the scenario's)")
      .option("--rate-hz", "R", "loop rate, 100 to 10000 Hz (default 1000)")
      .flag("--realtime", "run the loop thread on the wall clock (else a simulated clock, as fast as possible)")
      .option("--watchdog-periods", "N", "real time: latch the watchdog fault when the loop wakes N periods late (default 5)")
      .output("FILE", "log CSV to write")
      .option("--plot", "FILE.png", "also draw the logged curves to a PNG")
      .option("--record", "FILE.tnrec", "also write the session recording (telenano replay; with net://: the master's end)")
      .option("--set", "KEY=VALUE[,...]", "override parameters of the scenario's preset (after its own overrides)")
      .option("--master-resolution-m", "M", "position sensor step of the virtual master (default 40e-6, Sec. 5.1.1; 0: exact)")
      .option("--seed", "N", "push-3d: the noise seed (default 1)");
  // --slave: sim, a rig (docs/rig.md) or net://HOST:PORT, a telenano
  // slave-serve across the link (docs/network.md).
  add_slave_options(args, " (net://: a telenano slave-serve across the link, docs/network.md)");
  add_link_options(args);
  if (!args.parse(argv)) return 0;
  if (!args.has("--scenario")) args.fail("--scenario is required");
  if (args.str("--scenario") == "push-3d") return teleop_push3d(args);
  haptics::ScenarioSetup setup = haptics::scenario_setup(args.str("--scenario"));
  setup.master.position_resolution_m = args.number("--master-resolution-m", setup.master.position_resolution_m, 0, 1e-3);
  haptics::ScenarioRunOptions options;
  const TeleopBasics basics = teleop_basics(args, setup.controller, setup.duration_s);
  const std::string& controller = basics.controller_name;
  options.controller = basics.controller;
  options.duration_s = basics.duration_s;
  options.rate_hz = basics.rate_hz;
  options.realtime = args.has("--realtime");
  options.watchdog_periods = int(args.integer("--watchdog-periods", options.watchdog_periods, 1, 1000));
  auto hand = make_operator(args.str("--operator", setup.default_operator), setup.default_operator);
  options.hand = hand.get();

  physics::ParamOverrides overrides;
  if (!setup.preset_overrides.empty()) overrides = physics::parse_overrides(setup.preset_overrides, "scenario " + setup.name);
  if (auto set = args.opt_str("--set")) {
    const physics::ParamOverrides more = physics::parse_overrides(*set);
    overrides.insert(overrides.end(), more.begin(), more.end());
  }
  const physics::Params params = physics::load_params(edge::preset_path(setup.preset), overrides);

  // Another slave than the in-process simulator: across the network link
  // (docs/network.md), or a rig (docs/rig.md), opened, then approached.
  const SlaveOptions slave_opts = slave_options(args);
  const std::optional<link::HostPort> server = net_slave_address(slave_opts.slave);
  if (server) {
    if (args.has("--dry-run") || args.has("--rig-set")) args.fail("--dry-run and --rig-set apply to a rig, not to net://");
    refuse_remote_without_key(args, server->host, "--slave net://");
  } else {
    refuse_link_options_without_net(args);
    if (!hardware_slave(args) && (args.has("--dry-run") || args.has("--rig-set")))
      open_cli_slave(args, params, {});  // refuses them on the sim slave, in one line
  }
  core::HeightMap surface;
  haptics::NanoSimulatorOptions sim;
  if (hardware_slave(args) && !server) sim = haptics::scenario_slave_options(setup, params, surface);
  std::string set = setup.preset_overrides;
  if (auto more = args.opt_str("--set")) set += (set.empty() ? "" : ",") + *more;
  const std::unique_ptr<ScenarioSlave> slave = open_scenario_slave(slave_opts, link_options(args), setup, params, sim, set);
  NetSession* net = slave->net.get();
  options.slave = slave->device();
  options.approach = slave->approach;
  options.limits = slave->limits;
  options.attach = slave->attach();
  if (slave->rig) options.stop = &stop_on_signals();

  if (auto path = args.opt_str("--record")) haptics::check_recording_target(*path);  // refused before the session
  const haptics::ScenarioRun run = haptics::run_scenario(setup, params, options);
  slave->close();
  if (auto path = args.opt_str("--record")) write_recording(*path, setup, controller, net, run.records);
  if (auto path = args.opt_str("--output")) write_log_csv(*path, run.records);
  if (auto path = args.opt_str("--plot")) write_plot(*path, setup, options.controller, run.records);

  const haptics::ScenarioSummary& s = run.summary;
  json::Value out;
  out["scenario"] = setup.name;
  out["controller"] = controller;
  json::put(out, s, kSummaryFields);
  json::Value faults;
  for (std::size_t k = 0; k < (slave->rig || net ? haptics::kFaultKinds : haptics::kLoopFaultKinds); ++k)
    faults[haptics::fault_name(k)] = s.fault_ticks[k];
  out["faults"] = faults;
  json::Value loop;
  loop["rate_hz"] = s.rate_hz;
  loop["deadline_misses"] = s.deadline_misses;
  loop["p99_period_error_s"] = s.p99_period_error_s;
  loop["median_compute_s"] = s.median_compute_s;
  // A watchdog trip explained: a wake that came late (the machine held the
  // thread) shows in max_period_error_s, a slow tick in max_compute_s.
  loop["max_period_error_s"] = run.stats.max_abs_period_error_s;
  loop["max_compute_s"] = run.stats.max_compute_s;
  loop["watchdog_trips"] = run.stats.watchdog_trips;
  loop["scheduling"] = run.scheduling;
  loop["ticks"] = run.stats.ticks;
  out["loop"] = loop;
  json::Value steady;
  steady["start_s"] = json::number_or_null(s.steady_window_start_s);
  steady["end_s"] = json::number_or_null(s.steady_window_end_s);
  out["steady_window"] = steady;
  json::Array warnings;
  for (const auto& w : run.warnings) warnings.emplace_back(w);
  if (args.has("--dry-run"))
    warnings.emplace_back("dry run: every value the slave would have written went to stderr; nothing moved, no approach");
  out["notes"] = json::Value(warnings);
  if (slave->rig) {
    json::Value sj = slave_json(slave->rig->device().status());
    if (run.approach) {
      sj["approach"] = json::object(*run.approach, kApproachFields);
    }
    out["slave"] = sj;
  }
  if (net) out["link"] = link_json(*net->slave, net->server, net->scheme, net->emulator);
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
