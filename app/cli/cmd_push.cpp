// `telenano push`: one simulated push of Sec. 7.5.4 / 7.6.3 (the histories
// of Figs. 7.13-7.14 to CSV, a JSON summary with the shear point, the
// behaviour that emerged, the tribology read back from the zeta_z trace and
// the conditions of Eq. 7.1-7.10), or a parameter sweep (Figs. 7.16-7.19).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/link_cli.hpp"
#include "haptics/link/link_experiment.hpp"
#include "app/cli/params_cli.hpp"
#include "app/cli/push_recording.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/cli/stop_signals.hpp"
#include "haptics/session/recording.hpp"
#include "haptics/slaves/procedures.hpp"
#include "app/edge/line_plot.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"
#include "physics/pushing/push_conditions.hpp"
#include "physics/pushing/push_run.hpp"
#include "physics/pushing/push_static.hpp"
#include "physics/tribology/tribology.hpp"

namespace telenano::app {

namespace {

using physics::PushSample;

const char* kColumns =
    "t_s,stage_m,zeta_y_m,zeta_z_m,particle_y_m,particle_z_m,theta_rad,beta_tilde_rad,pushed_m,tip_normal_N,"
    "tip_friction_N,substrate_load_N,substrate_friction_N,rolling_moment_N_m,substrate_slipping,tip_slipping,"
    "rolling_slipping,zeta_lateral_m,particle_lateral_m";

void write_history_csv(const std::vector<PushSample>& history, const std::string& path) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  out << kColumns << '\n';
  auto n = [](double x) { return json::format_number(x); };
  for (const auto& h : history) {
    const auto& f = h.forces;
    out << n(h.time_s) << ',' << n(h.stage_m) << ',' << n(h.zeta_y_m) << ',' << n(h.zeta_z_m) << ','
        << n(h.particle_y_m) << ',' << n(h.particle_z_m) << ',' << n(h.theta_rad) << ',' << n(h.beta_tilde_rad)
        << ',' << n(h.pushed_m) << ',' << n(f.tip_normal_N) << ',' << n(f.tip_friction_N) << ','
        << n(f.substrate_load_N) << ',' << n(f.substrate_friction_N) << ',' << n(f.rolling_moment_N_m) << ','
        << int(h.substrate_slipping) << ',' << int(h.tip_slipping) << ',' << int(h.rolling_slipping) << ','
        << n(h.zeta_lateral_m) << ',' << n(h.particle_lateral_m) << '\n';
  }
  file.commit();
}

json::Value number_or_null(double x) { return std::isfinite(x) ? json::Value(x) : json::Value(nullptr); }

physics::DeflectionTrace trace_of(const std::vector<PushSample>& history) {
  physics::DeflectionTrace t;
  for (const auto& h : history) {
    t.t_s.push_back(h.time_s);
    t.zeta_z_m.push_back(h.zeta_z_m);
  }
  return t;
}

// Mean of a quantity over the last quarter of the push (the settled values
// of Figs. 7.16-7.19; the mean of a periodic motion, Sec. 7.4).
template <class F>
double late_mean(const std::vector<PushSample>& h, F get) {
  const std::size_t from = h.size() * 3 / 4;
  double s = 0;
  for (std::size_t i = from; i < h.size(); ++i) s += get(h[i]);
  return h.size() > from ? s / double(h.size() - from) : 0.0;
}

void plot_history(const std::vector<PushSample>& h, const std::string& path, const std::string& title) {
  edge::PlotPanel deflection{title + ": cantilever deflection (Fig. 7.13)", "t [s]", "nm", {}};
  edge::PlotPanel particle{"particle position from its start (Fig. 7.13)", "t [s]", "nm", {}};
  edge::PlotPanel angle{"contact angle beta~ (Fig. 7.14)", "t [s]", "deg", {}};
  edge::PlotSeries zy{{}, {}, "zeta_y", 0x1f77b4}, zz{{}, {}, "zeta_z", 0xd62728};
  edge::PlotSeries py{{}, {}, "y (lab)", 0x2ca02c}, pz{{}, {}, "z", 0x9467bd};
  edge::PlotSeries b{{}, {}, "beta~", 0xff7f0e};
  for (const auto& s : h) {
    zy.x.push_back(s.time_s), zy.y.push_back(s.zeta_y_m * 1e9);
    zz.x.push_back(s.time_s), zz.y.push_back(s.zeta_z_m * 1e9);
    py.x.push_back(s.time_s), py.y.push_back(s.particle_y_m * 1e9);
    pz.x.push_back(s.time_s), pz.y.push_back(s.particle_z_m * 1e9);
    b.x.push_back(s.time_s), b.y.push_back(s.beta_tilde_rad * 180.0 / std::numbers::pi);
  }
  deflection.series = {zy, zz};
  particle.series = {py, pz};
  angle.series = {b};
  edge::write_plot_png(path, {deflection, particle, angle}, 900, 230);
}

struct SweepSpec {
  std::string key;
  double from = 0, to = 0;
  int count = 0;
};

// The options that set a parameter of the set by its own name.
const std::vector<NamedParam> kNamedParams{
    {"--speed-m-per-s", "push_speed_m_per_s", "V", "stage speed"},
    {"--direction-deg", "push_direction_deg", "PHI", "push direction from the cantilever axis", "0 = along it, today's push"}};

SweepSpec parse_sweep(const Args& args, const std::string& text) {
  SweepSpec s;
  const auto eq = text.find('=');
  if (eq == std::string::npos) args.fail("--sweep: expected KEY=FROM:TO:N, got '" + text + "'");
  s.key = text.substr(0, eq);
  const std::string rest = text.substr(eq + 1);
  const auto c1 = rest.find(':'), c2 = rest.find(':', c1 == std::string::npos ? 0 : c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos)
    args.fail("--sweep: expected KEY=FROM:TO:N, got '" + text + "'");
  const auto from = parse_double(rest.substr(0, c1)), to = parse_double(rest.substr(c1 + 1, c2 - c1 - 1));
  const auto n = parse_integer(rest.substr(c2 + 1));
  if (!from || !to || !n || *n < 2 || *n > 200)
    args.fail("--sweep: FROM and TO must be numbers and N an integer in [2, 200], got '" + text + "'");
  if (!physics::find_param(s.key)) args.fail("--sweep: '" + s.key + "' is not a parameter key");
  s.from = *from, s.to = *to, s.count = int(*n);
  return s;
}

physics::PushOptions options_from(const Args& args) {
  physics::PushOptions o;
  if (args.choice("--cantilever", "coupled", {"coupled", "diagonal"}) == "diagonal")
    o.cantilever = physics::PushCantilever::diagonal;
  o.lock_rotation = args.has("--lock-rotation");
  return o;
}

int run_sweep(const Args& args, const physics::Params& base, const SweepSpec& sweep, double distance,
              const std::string& path) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  const physics::ParamSpec* spec = physics::find_param(sweep.key);
  out << sweep.key << ",particle_y_m,zeta_z_m,zeta_y_m,zeta_z_peak_m,shear_point_m,pushed_m,behaviour,faults\n";
  edge::PlotSeries y{{}, {}, "y (settled)", 0x2ca02c, false, true}, z{{}, {}, "zeta_z (settled)", 0xd62728, false, true};
  json::Value rows = json::Array{};
  for (int i = 0; i < sweep.count; ++i) {
    const double v = sweep.from + (sweep.to - sweep.from) * double(i) / double(sweep.count - 1);
    physics::ParamOverrides o = param_overrides(args, kNamedParams);
    o.push_back(physics::raw_param_from_text(sweep.key, json::format_number(v), "command line --sweep"));
    const physics::Params p = physics::load_params(base.origin, o);  // derived defaults follow the swept key
    const physics::PushModel m = physics::make_push_model(p, options_from(args));
    physics::PushRunOptions ro;
    ro.distance_m = distance;
    ro.sample_step_m = distance / 2000.0;
    const physics::PushRun run = physics::run_push(m, ro);
    const auto tri = physics::analyse_trace(m, trace_of(run.history));
    const double py = late_mean(run.history, [](const PushSample& s) { return s.particle_y_m; });
    const double zz = late_mean(run.history, [](const PushSample& s) { return s.zeta_z_m; });
    const double zy = late_mean(run.history, [](const PushSample& s) { return s.zeta_y_m; });
    const double peak = tri.has_peak ? tri.peaks.front().zeta_z_m : NAN;
    const double shear = run.final_state.substrate_sheared                 ? run.final_state.substrate_shear_stage_m
                         : run.final_state.shear == physics::ShearKind::none ? NAN
                                                                             : run.final_state.shear_stage_m;
    const char* behaviour = physics::push_behaviour_name(run.motion.behaviour);
    out << json::format_number(v) << ',' << json::format_number(py) << ',' << json::format_number(zz) << ','
        << json::format_number(zy) << ',' << (std::isfinite(peak) ? json::format_number(peak) : "") << ','
        << (std::isfinite(shear) ? json::format_number(shear) : "") << ',' << json::format_number(run.motion.pushed_m)
        << ',' << behaviour << ',' << run.final_state.faults << '\n';
    y.x.push_back(v), y.y.push_back(py * 1e9);
    z.x.push_back(v), z.y.push_back(zz * 1e9);
    json::Value row;
    row[sweep.key] = v;
    row["behaviour"] = behaviour;
    row["faults"] = run.final_state.faults;
    rows.push_back(row);
  }
  file.commit();
  if (auto plot = args.opt_str("--plot")) {
    const std::string x_label = sweep.key + " [" + spec->unit + "]";
    edge::write_plot_png(*plot,
                   {edge::PlotPanel{"settled particle y ('o' in Figs. 7.16-7.19)", x_label, "nm", {y}},
                    edge::PlotPanel{"settled zeta_z ('x' in Figs. 7.16-7.19)", x_label, "nm", {z}}},
                   900, 260);
  }
  json::Value summary;
  summary["sweep"] = sweep.key;
  summary["points"] = sweep.count;
  summary["distance_m"] = distance;
  summary["rows"] = rows;
  summary["output"] = path;
  std::cout << summary.dump_pretty() << "\n";
  return 0;
}

// The slave a push drives: a rig of its own (--slave comedi:..|nanonis://..)
// or a telenano slave-serve across the link (--slave net://, docs/network.md),
// whose server keeps its own safety: the procedure's approach and limits are
// then the rig schema's defaults.
struct PushSlave {
  std::unique_ptr<CliSlave> rig;
  std::unique_ptr<NetSession> net;
  haptics::ApproachConfig approach;
  haptics::SlaveSafetyLimits limits;
  haptics::SlaveDevice& device() { return net ? *net->slave : rig->device(); }
};

std::unique_ptr<PushSlave> open_push_slave(const Args& args, const physics::Params& params,
                                           const haptics::NanoSimulatorOptions& sim, double load_N) {
  auto out = std::make_unique<PushSlave>();
  if (auto server = net_slave_address(args.str("--slave"))) {
    if (args.has("--dry-run") || args.has("--rig-set")) args.fail("--dry-run and --rig-set apply to a rig, not to net://");
    if (!args.has("--preset")) args.fail("--slave net://: the slave loads a preset by name: give --preset, not --params");
    if (link_scheme(args) == link::Scheme::model_mediated)
      args.fail("--scheme model-mediated renders a scenario's local model (teleop); a push across the link takes "
                "none, wave or tdpa");
    json::Value request;  // the slave's Nano Simulator: the push's preset and --set
    request["preset"] = args.str("--preset");
    request["set"] = args.str("--set", "");
    // The scheme's parameters in slave units: those of the thesis' press on
    // silicon (touch-si), the link's tested session (docs/network.md).
    const link::SchemeParams scheme = link::scenario_scheme_params(haptics::scenario_setup("touch-si"), link_scheme(args));
    out->net = open_net_procedure(args, *server, scheme, request, params, sim, load_N);
    const haptics::RigConfig defaults = haptics::rig_schema_defaults();
    out->approach = defaults.approach, out->limits = defaults.limits;
    return out;
  }
  refuse_link_options_without_net(args);
  out->rig = open_cli_slave(args, params, sim);
  out->approach = out->rig->opened.rig.approach, out->limits = out->rig->opened.rig.limits;
  return out;
}

// A push on a rig or across the link (--slave): the stage moves the sample
// under the tip in contact and the deflection is recorded
// (haptics/slaves/procedures.hpp); the trace is what `telenano tribology`
// reads (t_s, zeta_z_m).
int push_on_slave(const Args& args, const physics::Params& params, double distance, const std::string& path) {
  if (args.has("--sweep")) args.fail("--sweep simulates; it does not run on a rig (--slave)");
  haptics::NanoSimulatorOptions sim;
  sim.contact_model = params.interaction.contact_model;
  const double load = args.number("--load-N", 50e-9, 1e-12, 1e-5);
  auto slave = open_push_slave(args, params, sim, load);
  haptics::SlaveDevice& device = slave->device();
  haptics::ProcedureClock clock(device);
  clock.set_stop_flag(&stop_on_signals());
  const haptics::RigPush push =
      haptics::push_on_rig(device, clock, slave->approach, slave->limits, load, distance, params.pushing.speed_m_per_s);
  if (slave->net) slave->net->slave->close();
  core::OutputFile file(path);  // whole or not at all (docs/files.md)
  std::ostream& out = file.stream();
  out << "t_s,x_m,y_m,z_m,deflection_V,zeta_z_m,F_N\n";
  for (const auto& r : push.rows)
    out << json::format_number(r.t_s) << ',' << json::format_number(r.x_m) << ',' << json::format_number(r.y_m) << ','
        << json::format_number(r.z_m) << ',' << json::format_number(r.deflection_V) << ','
        << json::format_number(r.zeta_z_m) << ',' << json::format_number(r.force_N) << '\n';
  file.commit();
  if (!push.fault.empty())
    throw InputError("push on " + args.str("--slave") + ": stopped after " + std::to_string(push.rows.size()) +
                     " rows: " + push.fault + " (the rows so far are in " + path + ")");
  json::Value j;
  j["slave"] = slave_json(device.status());
  if (slave->net) {
    j["slave"]["kind"] = "net";
    j["link"] = link_json(*slave->net->slave, slave->net->server, slave->net->scheme, slave->net->emulator);
  }
  j["load_N"] = load;
  j["distance_m"] = distance;
  j["speed_m_per_s"] = params.pushing.speed_m_per_s;
  j["contact_z_m"] = push.approach.contact_z_m;
  double zmax = 0;
  for (const auto& r : push.rows) zmax = std::max(zmax, std::abs(r.zeta_z_m));
  j["zeta_z_max_m"] = zmax;
  j["rows"] = push.rows.size();
  j["output"] = path;
  std::cout << j.dump_pretty() << "\n";
  return 0;
}

}  // namespace

int cmd_push(const Argv& argv) {
  Args args("telenano push", "--preset P [--distance-m D] [--speed-m-per-s V] [overrides] -o push.csv",
            "Simulate pushing a particle with the AFM tip while the stage moves at V (thesis Sec. 7.3.3,\n"
            "Eq. 7.11; docs/pushing.md): static phase, shear point, then sliding, stick-slip or rolling as\n"
            "they emerge from the friction and adhesion of the set. Writes the histories as CSV with one row\n"
            "per stage step (" +
                std::string(kColumns) +
                ")\n"
                "and prints one JSON object: shear_point_m (stage travel when the particle first gave way),\n"
                "zeta_z_peak_m (the first shearing peak of zeta_z), behaviour (sliding|stick-slip|rolling, from\n"
                "the simulated motion; stuck when it never gave way), mu_s_estimate and contact_radius_m (the\n"
                "tribology of Sec. 7.6 read back from the zeta_z trace), final_particle_xy_m (on the sample,\n"
                "from its start, pushed along +y) and conditions (Eq. 7.1, 7.2, 7.6, 7.7, 7.10, each with holds,\n"
                "lhs, rhs and why). --sweep KEY=FROM:TO:N runs one push per value instead and writes the\n"
                "settled values (Figs. 7.16-7.19).\n"
                "With --slave (a rig, docs/rig.md) it pushes on the rig instead: the tip approached to --load-N,\n"
                "the stage moved by D along +y at V, the deflection recorded: t_s,x_m,y_m,z_m,deflection_V,\n"
                "zeta_z_m,F_N (the trace telenano tribology reads). With --slave net://HOST:PORT (a telenano\n"
                "slave-serve, docs/network.md; --preset is sent, the slave keeps its own safety) the same across\n"
                "the link, with --scheme and the emulator's --link-*; the JSON gains \"link\".");
  add_param_options(args);
  args.option("--distance-m", "D", "stage travel (default 11e-6, Sec. 7.6.3)");
  add_named_params(args, kNamedParams);
  args.option("--rows", "N", "history rows (default 4000)")
      .option("--cantilever", "MODEL", "coupled (Eq. 3.3, default) or diagonal (k_y = k_c/c2, k_z = k_c as Eq. 7.8)")
      .flag("--lock-rotation", "keep the particle from turning (Eq. 7.8's static model)")
      .option("--sweep", "KEY=FROM:TO:N", "sweep a parameter (e.g. cantilever_tilt_deg=5:30:11)")
      .option("--plot", "FILE.png", "plot the histories (or the sweep) to a PNG")
      .option("--output", "FILE", "CSV file to write")
      .option("--load-N", "F", "with --slave: the normal load the tip is pressed with first (default 50e-9)")
      .option("--record", "FILE.tnrec",
              "record the push as a session (mode push: every row, the particle's track; telenano replay)")
      .alias("-o", "--output");
  add_slave_options(args, " (net://: a telenano slave-serve across the link, docs/network.md)");
  add_link_options(args);
  if (!args.parse(argv)) return 0;
  if (!args.has("--output")) args.fail("an output file is needed: -o push.csv");
  const physics::Params params = params_from_args(args, kNamedParams);
  const double distance = args.number("--distance-m", 11e-6, 1e-10, 1e-3);
  if (!(params.pushing.speed_m_per_s > 0)) args.fail("--speed-m-per-s: the stage must move (push_speed_m_per_s > 0)");
  const std::string path = args.str("--output");
  if (hardware_slave(args)) return push_on_slave(args, params, distance, path);
  refuse_link_options_without_net(args);
  if (auto sweep = args.opt_str("--sweep")) return run_sweep(args, params, parse_sweep(args, *sweep), distance, path);
  const std::optional<std::string> record = args.opt_str("--record");
  if (record) haptics::check_recording_target(*record);  // refused before the run

  const physics::PushModel model = physics::make_push_model(params, options_from(args));
  physics::PushRunOptions ro;
  ro.distance_m = distance;
  ro.sample_step_m = distance / double(args.integer("--rows", 4000, 10, 1000000));
  const physics::PushRun run = physics::run_push(model, ro);
  write_history_csv(run.history, path);
  if (record)
    write_push_recording(*record, model, run.history, {args.opt_str("--preset").value_or(params.origin), distance});
  const physics::TribologyResult tri = physics::analyse_trace(model, trace_of(run.history));
  if (auto plot = args.opt_str("--plot"))
    plot_history(run.history, *plot, std::string(physics::push_behaviour_name(run.motion.behaviour)));

  const physics::PushState& s = run.final_state;
  json::Value out;
  // y*: the substrate's shear point when it sheared, else where the rolling
  // contact gave way (a rolling particle never shears its substrate).
  out["shear_point_m"] = s.substrate_sheared               ? json::Value(s.substrate_shear_stage_m)
                         : s.shear == physics::ShearKind::none ? json::Value(nullptr)
                                                               : json::Value(s.shear_stage_m);
  out["zeta_z_peak_m"] = tri.has_peak ? json::Value(tri.peaks.front().zeta_z_m) : json::Value(nullptr);
  out["behaviour"] = physics::push_behaviour_name(run.motion.behaviour);
  const bool on_curve = tri.model_estimate.valid;
  out["mu_s_estimate"] = tri.has_peak ? json::Value(on_curve ? tri.model_estimate.mu_s : tri.estimate.mu_s)
                                      : json::Value(nullptr);
  out["contact_radius_m"] = tri.has_peak ? json::Value(on_curve ? tri.model_estimate.contact_radius_m
                                                                : tri.estimate.contact_radius_m)
                                         : json::Value(nullptr);
  json::Array xy{json::Value(0.0), json::Value(run.motion.pushed_m)};
  out["final_particle_xy_m"] = xy;
  out["conditions"] = physics::conditions_json(physics::check_push_conditions(model));
  // Beyond the contract: what else a user wants to know about the push.
  out["shear_kind"] = s.substrate_sheared ? "substrate" : s.shear == physics::ShearKind::rolling ? "rolling" : "none";
  out["first_give_way"] = s.shear == physics::ShearKind::substrate ? "substrate"
                          : s.shear == physics::ShearKind::rolling ? "rolling"
                                                                   : "none";
  out["first_give_way_m"] = s.shear == physics::ShearKind::none ? json::Value(nullptr) : json::Value(s.shear_stage_m);
  out["behaviour_from_trace"] = tri.classification.behaviour;
  const physics::RegimePrediction predicted = physics::predict_regime(model);
  out["predicted_behaviour"] = predicted.behaviour;
  out["predicted_reason"] = predicted.reason;
  out["estimate_method"] = on_curve ? "loading curve" : "Eq. 7.19-7.21 corrected";
  out["mu_s_closed_form"] = tri.has_peak ? json::Value(tri.estimate.mu_s) : json::Value(nullptr);
  out["rolled_m"] = run.motion.rolled_m;
  out["substrate_restarts"] = run.motion.substrate_restarts;
  out["tip_restarts"] = run.motion.tip_restarts;
  out["particle_y_settled_m"] = late_mean(run.history, [](const PushSample& h) { return h.particle_y_m; });
  out["zeta_z_settled_m"] = late_mean(run.history, [](const PushSample& h) { return h.zeta_z_m; });
  out["slip_events"] = s.events;
  out["faults"] = s.faults;
  out["regularised_solves"] = s.regularised_solves;
  out["wall_s"] = run.wall_s;
  out["simulated_s"] = s.time_s;
  out["speed_vs_real_time"] = number_or_null(run.wall_s > 0 ? s.time_s / run.wall_s : NAN);
  out["rows"] = run.history.size();
  out["output"] = path;
  if (record) out["record"] = *record;
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
