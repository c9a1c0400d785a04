#include "app/cli/teleop_push3d.hpp"
#include "app/cli/teleop_options.hpp"

#include <cmath>
#include <iostream>

#include "app/edge/assets.hpp"
#include "haptics/session/push3d_scenario.hpp"
#include "haptics/session/push3d_recording.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {

using haptics::Teleop3dRecord;
constexpr const char* kAxes[3] = {"x", "y", "z"};

// Beside the 1-DOF columns (t_s,x_m_m,F_m_N,...): each axis' master and
// slave position and force, the motor force, the two deflection channels,
// the tip and the particle (truth), the contacts and the fault bits.
void write_log_csv(const std::string& path, const std::vector<Teleop3dRecord>& rows) {
  core::OutputFile file(path);
  std::ostream& out = file.stream();
  // The per-axis names are the recording's axis columns (x_m_m ... tau_m_z_N).
  out << "t_s";
  for (std::size_t c = 0; c < haptics::kAxisTripleColumns; ++c) out << ',' << haptics::axis_columns()[c];
  out << ",normal_V,lateral_V,zeta_lateral_m,tip_x_m,tip_y_m,tip_height_m,"
         "p0_x_m,p0_y_m,substrate_contact,particle_contact,fault\n";
  auto put3 = [&](const std::array<double, 3>& v) {
    for (double x : v) out << ',' << json::format_number(x);
  };
  for (const Teleop3dRecord& r : rows) {
    out << json::format_number(r.t_s);
    put3(r.master_x_m), put3(r.master_F_N), put3(r.slave_x_m), put3(r.slave_F_N), put3(r.master_tau_N);
    for (double x : {r.normal_V, r.lateral_V, r.zeta_lateral_m, r.tip_x_m, r.tip_y_m, r.tip_height_m, r.particle_x_m,
                     r.particle_y_m})
      out << ',' << json::format_number(x);
    out << ',' << int(r.substrate_contact) << ',' << int(r.particle_contact) << ',' << r.fault << '\n';
  }
  file.commit();
}

// The session recording (mode push-3d; haptics/session/push3d_recording.hpp).
void write_recording(const std::string& path, const haptics::Push3dSetup& setup, const std::string& controller,
                     const haptics::Push3dRun& run) {
  haptics::Push3dRecordingMeta meta;
  meta.scenario = setup.name;
  meta.preset = setup.preset;
  meta.controller = controller;
  meta.particle_radius_m = run.particle_radius_m;
  meta.tip_radius_m = run.tip_radius_m;
  for (std::size_t k = 0; k < 3; ++k) meta.alpha_p[k] = run.summary.axes[k].alpha_p, meta.alpha_f[k] = run.summary.axes[k].alpha_f;
  haptics::RecordingWriter writer(path, haptics::push3d_recording_header(meta));
  for (const Teleop3dRecord& r : run.records) haptics::add_push3d_tick(writer, r, meta);
  writer.close();
}

json::Value per_axis(const haptics::Push3dSummary& s, double haptics::Push3dAxisSummary::*field) {
  json::Value v;
  for (std::size_t k = 0; k < 3; ++k) v[kAxes[k]] = json::number_or_null(s.axes[k].*field);
  return v;
}

}  // namespace

int teleop_push3d(const Args& args) {
  for (const char* refused : {"--operator", "--slave", "--plot", "--rig-set", "--dry-run"})
    if (args.has(refused))
      args.fail(std::string(refused) + " does not apply to --scenario push-3d (scripted per axis, the in-process "
                                       "pushing model; docs/haptics.md)");
  haptics::Push3dSetup setup = haptics::push3d_setup();
  setup.master.position_resolution_m = args.number("--master-resolution-m", setup.master.position_resolution_m, 0, 1e-3);
  haptics::Push3dRunOptions options;
  const TeleopBasics basics = teleop_basics(args, setup.controller, setup.duration_s);
  const std::string& controller = basics.controller_name;
  options.controller = basics.controller;
  options.duration_s = basics.duration_s;
  options.rate_hz = basics.rate_hz;
  if (args.has("--realtime")) args.fail("--realtime: push-3d runs on the simulated clock (the app runs it live)");
  options.seed = std::uint64_t(args.integer("--seed", 1, 0, 1LL << 53));

  physics::ParamOverrides overrides = physics::parse_overrides(setup.preset_overrides, "scenario " + setup.name);
  if (auto set = args.opt_str("--set")) {
    const physics::ParamOverrides more = physics::parse_overrides(*set);
    overrides.insert(overrides.end(), more.begin(), more.end());
  }
  const physics::Params params = physics::load_params(edge::preset_path(setup.preset), overrides);
  if (auto path = args.opt_str("--record")) haptics::check_recording_target(*path);
  const haptics::Push3dRun run = haptics::run_push3d(setup, params, options);
  if (auto path = args.opt_str("--record")) write_recording(*path, setup, controller, run);
  if (auto path = args.opt_str("--output")) write_log_csv(*path, run.records);

  const haptics::Push3dSummary& s = run.summary;
  json::Value out;
  out["scenario"] = setup.name;
  out["controller"] = controller;
  out["contact_time_s"] = json::number_or_null(s.contact_time_s);
  out["particle_contact_time_s"] = json::number_or_null(s.particle_contact_time_s);
  out["pushed_m"] = s.pushed_m;
  out["pushes"] = s.pushes;
  out["particle_start_m"] = json::Value(json::Array{json::Value(s.particle_start_m[0]), json::Value(s.particle_start_m[1])});
  out["particle_end_m"] = json::Value(json::Array{json::Value(s.particle_end_m[0]), json::Value(s.particle_end_m[1])});
  out["alpha_p"] = per_axis(s, &haptics::Push3dAxisSummary::alpha_p);
  out["alpha_f"] = per_axis(s, &haptics::Push3dAxisSummary::alpha_f);
  out["alpha_f_lateral_range_rule"] = run.range_rule_lateral_alpha_f;
  out["force_ratios"] = per_axis(s, &haptics::Push3dAxisSummary::force_ratio);
  out["position_ratios"] = per_axis(s, &haptics::Push3dAxisSummary::position_ratio);
  out["steady_master_velocity_m_per_s"] = per_axis(s, &haptics::Push3dAxisSummary::master_velocity_m_per_s);
  out["max_F_m_N"] = per_axis(s, &haptics::Push3dAxisSummary::max_F_m_N);
  json::Value windows;
  for (std::size_t k = 0; k < 3; ++k) {
    json::Value w;
    w["start_s"] = json::number_or_null(s.axes[k].window_start_s);
    w["end_s"] = json::number_or_null(s.axes[k].window_end_s);
    windows[kAxes[k]] = w;
  }
  out["steady_windows"] = windows;
  json::Value faults;
  for (std::size_t k = 0; k < haptics::kFaultKinds; ++k) faults[haptics::fault_name(k)] = s.fault_ticks[k];
  out["faults"] = faults;
  json::Value loop;
  loop["rate_hz"] = options.rate_hz;
  loop["ticks"] = run.stats.ticks;
  loop["scheduling"] = run.scheduling;
  out["loop"] = loop;
  json::Array notes;
  for (const auto& n : run.notes) notes.emplace_back(n);
  out["notes"] = json::Value(notes);
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
