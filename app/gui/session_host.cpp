// [SECTION] The shared teleoperation session: histories, the session's start
// and stop, the views of its sample, replays, recording, the session panel.
#include "app/gui/session_host.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/edge/assets.hpp"
#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

// [SECTION] Histories ---------------------------------------------------------------

void SignalHistory::clear() {
  const double a = alpha_p;
  *this = SignalHistory{};
  alpha_p = a;
}

void SignalHistory::append(const haptics::TeleopRecord& r) {
  if (!contact.empty() && r.contact && !contact.back()) contact_times_s.push_back(r.t_s);
  if (contact.empty() && r.contact) contact_times_s.push_back(r.t_s);
  t_s.push_back(r.t_s);
  master_x_m.push_back(r.master_x_m);
  // The stage's own position (the simulator's truth; a rig reports its
  // sensor): the LVDT reading x_s carries 10 nm steps and 20 nm of noise,
  // 5 um each at alpha_p = 4e-3, which would bury the plot.
  stage_z_over_alpha_p_m.push_back(alpha_p > 0 ? r.stage_z_m / alpha_p : NAN);
  master_F_N.push_back(r.master_F_N);
  alpha_f_slave_F_N.push_back(r.alpha_f_slave_F_N);
  slave_F_N.push_back(r.slave_F_N);
  gap_m.push_back(r.gap_m);
  tip_x_m.push_back(r.tip_x_m);
  tip_y_m.push_back(r.tip_y_m);
  surface_m.push_back(r.surface_height_m);
  stage_z_m.push_back(r.stage_z_m);
  alpha_p_master_x_m.push_back(r.alpha_p_master_x_m);
  contact.push_back(r.contact ? 1 : 0);
}

void SignalHistory::trim(std::size_t keep) {
  if (t_s.size() <= keep + keep / 4) return;  // drop in blocks, not every frame
  const long drop = long(t_s.size() - keep);
  for (auto* v : {&t_s, &master_x_m, &stage_z_over_alpha_p_m, &master_F_N, &alpha_f_slave_F_N, &slave_F_N, &gap_m,
                  &tip_x_m, &tip_y_m, &surface_m, &stage_z_m, &alpha_p_master_x_m})
    v->erase(v->begin(), v->begin() + drop);
  contact.erase(contact.begin(), contact.begin() + drop);
  const double t0 = t_s.front();
  contact_times_s.erase(contact_times_s.begin(), std::lower_bound(contact_times_s.begin(), contact_times_s.end(), t0));
}

void PathHistory::append(const haptics::TeleopRecord& r) {
  if (!started && start_m && std::hypot(r.tip_x_m - start_m->x(), r.tip_y_m - start_m->y()) > 1e-12) return;
  const double ds = started ? std::hypot(r.tip_x_m - last_x_m, r.tip_y_m - last_y_m) : 0.0;
  started = true;
  last_x_m = r.tip_x_m, last_y_m = r.tip_y_m;
  s_m.push_back((s_m.empty() ? 0.0 : s_m.back()) + ds);
  surface_m.push_back(r.surface_height_m);
  alpha_p_master_x_m.push_back(r.alpha_p_master_x_m);
  stage_z_m.push_back(r.stage_z_m);
  alpha_f_slave_F_N.push_back(r.alpha_f_slave_F_N);
  master_F_N.push_back(r.master_F_N);
}

// [SECTION] The session ---------------------------------------------------------------

SessionHost::SessionHost(ModeHost& host, const SessionOptions& options)
    : host_(host),
      options_(options),
      params_(edge::assets_dir() + "/params"),
      plot_positions_("positions", {"t", "s"}, {"x", "m"}),
      plot_forces_("forces", {"t", "s"}, {"F", "N"}) {
  for (Plot* p : {&plot_positions_, &plot_forces_}) {
    p->export_dir = host_.out_dir();
    p->follow_window = 10;
  }
}

SessionHost::~SessionHost() { stop(); }

void SessionHost::load_scenario(const std::string& scenario, bool start_it) {
  choices_ = scenario_choices(scenario);
  const std::string why = params_.load_file(scenario_preset(scenario), scenario_overrides(scenario));
  if (!why.empty()) error_ = why;
  shown_map_.reset();
  om_ = core::Image{};
  if (start_it) start();
}

void SessionHost::start() {
  stop();
  if (disconnected_ || held_) return;
  error_.clear();
  history_.clear();
  path_history_.clear();
  next_row_ = 0;
  have_snap_ = false;
  tick_samples_.clear();
  master_.release();
  try {
    auto setup = std::make_unique<TrainingSetup>(make_training_setup(choices_, params_.params()));
    setup->config.loop.request_fifo = options_.realtime_priority;
    setup->config.loop.watchdog_periods = options_.watchdog_periods;
    const bool new_sample = !setup_ || setup_->scenario.name != setup->scenario.name;
    setup_ = std::move(setup);
    if (new_sample) om_ = core::Image{}, shown_map_.reset();
    history_.alpha_p = setup_->scaling.alpha_p;
    // A new sample starts at its Eq. 5.6 limit; a restart keeps a slower choice.
    if (new_sample || path_speed_m_per_s_ <= 0 || path_speed_m_per_s_ > setup_->speed_limit_m_per_s)
      path_speed_m_per_s_ = setup_->speed_limit_m_per_s;
    if (setup_->tactile) master_.set_held_force(held_force_N_);
    if (observing()) {
      open_observer();
      params_.mark_applied();
      return;
    }
    // Another slave: opened for this scenario by the command line's factory
    // (app/cli/scenario_slave.hpp), a rig approached as the session starts.
    haptics::SessionConfig& config = setup_->config;
    slave_ = open_scenario_slave(options_.slave, options_.link, setup_->scenario, setup_->params, config.slave,
                                 setup_->scenario.preset_overrides);
    config.device = slave_->device();
    config.approach = slave_->approach;
    config.limits = slave_->limits;
    config.attach = slave_->attach();
    params_.mark_applied();
    // A rig: its approach (real time) and the loop's start on the worker.
    if (config.approach) return launch_opening(config);
    live_ = std::make_unique<haptics::LiveSession>(setup_->params, config);
    // The loop logs the lateral position it was last told: tell it where the tip is.
    live_->post({haptics::LoopCommand::Kind::SetTipXY, setup_->tip_x0_m, setup_->tip_y0_m});
  } catch (const std::exception& e) {
    error_ = e.what();
    live_.reset();
    slave_.reset();
  }
}

void SessionHost::stop() {
  // An approach under way stops at its next tick (the slave is closed below).
  if (opening_.valid()) {
    opening_stop_ = true;
    try {
      opening_.get();
    } catch (const std::exception&) {
    }
  }
  if (recording()) stop_recording();
  live_.reset();
  opening_params_.reset();
  opening_config_.reset();
  if (observer_command_.valid()) observer_command_.wait();  // its answer, before the client goes
  observer_command_ = {};
  observer_.reset();
  // The link's goodbye, then a rig's outputs left safe (its destructor).
  if (slave_) {
    try {
      slave_->close();
    } catch (const std::exception& e) {
      error_ = std::string("closing the slave: ") + e.what();
    }
  }
  slave_.reset();
  have_snap_ = false;
}

// [SECTION] The opening on its worker ----------------------------------------------------

void SessionHost::launch_opening(const haptics::SessionConfig& config) {
  opening_stop_ = false;
  opening_time_s_ = 0;
  frames_while_opening_ = 0;
  opening_since_ = std::chrono::steady_clock::now();
  auto c = std::make_shared<haptics::SessionConfig>(config);
  c->approach_stop = &opening_stop_;
  c->approach_time_s = &opening_time_s_;
  opening_config_ = c;
  opening_params_ = std::make_shared<const physics::Params>(setup_->params);
  opening_ = std::async(std::launch::async, [p = opening_params_, c = opening_config_] {
    return std::make_unique<haptics::LiveSession>(*p, *c);
  });
}

void SessionHost::adopt_opening(bool wait) {
  if (!opening_.valid()) return;
  if (!wait && opening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  try {
    live_ = opening_.get();
    live_->post({haptics::LoopCommand::Kind::SetTipXY, setup_->tip_x0_m, setup_->tip_y0_m});
  } catch (const std::exception& e) {
    // The approach failed (no surface, the slave's fault): said, and the slave closed (left safe).
    const std::string why = e.what();
    stop();
    error_ = why;
  }
}

std::string SessionHost::opening_text() const {
  if (!opening_.valid()) return "";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - opening_since_).count();
  char buf[160];
  std::snprintf(buf, sizeof buf, "approaching %s: %.2f s on the slave (%.1f s)", options_.slave.slave.c_str(),
                opening_time_s_.load(std::memory_order_relaxed), wall);
  return buf;
}

// [SECTION] The slave ---------------------------------------------------------------

void SessionHost::connect(const std::string& slave) {
  stop();
  disconnected_ = false;
  options_.slave = SlaveOptions{};
  options_.slave.slave = slave;
  start();
}

void SessionHost::set_held(bool held) {
  held_ = held;
  if (held_) stop();
}

void SessionHost::choose_slave(const std::string& slave) {
  stop();
  disconnected_ = false;
  error_.clear();
  options_.slave.slave = slave;
}

void SessionHost::disconnect() {
  stop();
  disconnected_ = true;
  error_.clear();
}

std::optional<haptics::SlaveStatus> SessionHost::slave_status() const {
  if (!live_ || !slave_ || !slave_->device()) return std::nullopt;
  return live_->session().slave().status();
}

void SessionHost::post(const haptics::LoopCommand& command) {
  if (live_) live_->post(command);
  if (!observer_) return;
  // An observer commands nothing: a reset goes to the server, which refuses
  // it (and counts it); the others stay here.
  ++refused_commands_;
  if (command.kind != haptics::LoopCommand::Kind::ResetFaults) {
    observer_answer_ = "observing: read-only, the command was not sent";
    return;
  }
  // The server's answer comes on a worker (up to its 3 s timeout), read by pull().
  if (observer_command_.valid()) {
    observer_answer_ = "a command is on its way: wait for the server's answer";
    return;
  }
  observer_answer_.clear();
  observer_command_ = std::async(std::launch::async, [client = observer_.get()]() -> std::string {
    try {
      const json::Value answer = client->try_command("reset_faults");
      const json::Value* why = answer.find("error");
      return why && why->is_string() ? why->as_string() : answer.dump();
    } catch (const std::exception& e) {
      return e.what();
    }
  });
}

// [SECTION] Observing --------------------------------------------------------------

void SessionHost::open_observer() {
  const link::HostPort at = link::parse_host_port(options_.observe, "--observe");
  observer_ = std::make_unique<link::ObserverClient>(at, link_key(options_.link.key_file, at.host, "--observe"));
  observer_started_ = false;
  // The remote sample for the views (a rig's slave-serve has none: the scenario's stays).
  try {
    observed_map_ = observer_->sample_image();
    om_ = core::Image{};
    shown_map_.reset();
  } catch (const InputError&) {
    observed_map_ = core::HeightMap{};
  }
}

void SessionHost::pull_observer() {
  if (!observer_->poll(0)) return;
  const link::ObserverFrame& f = observer_->frame();
  if (!observer_started_) {
    observer_z0_m_ = f.z_m, observer_started_ = true;
    observer_xy0_m_ = {f.tip_x_m, f.tip_y_m};
  }
  haptics::TeleopRecord r = link::observer_record(f, observer_z0_m_);
  // A server with no sample image: the views show the scenario's sample, and
  // the tip moves from its start point there as the remote tip moves.
  if (observed_map_.data.empty() && setup_) {
    r.tip_x_m += setup_->tip_x0_m - observer_xy0_m_.x();
    r.tip_y_m += setup_->tip_y0_m - observer_xy0_m_.y();
  }
  if (f.alpha_p > 0) history_.alpha_p = f.alpha_p;
  history_.append(r);
  trim_history();
  snap_ = haptics::TeleopSnapshot{};
  snap_.seq = f.ticks;
  snap_.t_s = r.t_s;
  snap_.master_x_m = snap_.cursor_m = snap_.master_x_ref_m = r.master_x_m;
  snap_.master_F_N = r.master_F_N;
  snap_.slave_x_m = r.slave_x_m;
  snap_.z_command_m = f.z_target_m;
  snap_.slave_F_N = r.slave_F_N;
  snap_.deflection_V = r.deflection_V;
  snap_.gap_m = r.gap_m;
  snap_.surface_height_m = r.surface_height_m;
  snap_.tip_x_m = r.tip_x_m, snap_.tip_y_m = r.tip_y_m;
  snap_.contact = r.contact;
  snap_.alpha_p = f.alpha_p, snap_.alpha_f = f.alpha_f;
  snap_.alpha_p_master_x_m = r.alpha_p_master_x_m;
  snap_.alpha_f_slave_F_N = r.alpha_f_slave_F_N;
  snap_.loop.ticks = f.ticks;
  have_snap_ = true;
}

void SessionHost::follow(const std::vector<Eigen::Vector2d>& path_m) {
  if (!live_ || path_m.size() < 2) return;
  path_history_.clear(path_m.front());
  live_->follow_path(path_m, path_speed_m_per_s_);
}

void SessionHost::hold_finger(double F_N) {
  master_.set_held_force(F_N);
  held_force_N_ = master_.held_force_N();
}

void SessionHost::set_feature_length(double feature_m) {
  if (!setup_ || !(feature_m > 0) || !std::isfinite(feature_m)) return;
  setup_->feature_length_m = std::min(feature_m, 1e-3);
  setup_->speed_limit_m_per_s = haptics::scan_speed_limit(setup_->feature_length_m, setup_->scaling_report.bandwidth_Hz);
}

// [SECTION] Once a frame ----------------------------------------------------------------

void SessionHost::pull(bool finger) {
  if (opening_.valid()) {
    ++frames_while_opening_;
    adopt_opening(false);
  }
  if (observer_command_.valid() && observer_command_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
    observer_answer_ = observer_command_.get();
  if (observer_ && !replaying_) return pull_observer();
  if (!live_ || replaying_) return;
  if (live_->latest(snap_)) have_snap_ = true;
  fresh_.clear();
  live_->copy_since(next_row_, fresh_);
  if (have_snap_ && snap_.alpha_p > 0) history_.alpha_p = snap_.alpha_p;
  const bool following_now = live_->following_path();
  for (const auto& r : fresh_) {
    history_.append(r);
    if (following_now || (path_history_.started && live_->path_progress() < 1.0)) path_history_.append(r);
  }
  trim_history();
  if (finger) live_->set_finger_force(master_.finger_force_N());
}

void SessionHost::update_loop_rate(double now_s) {
  if (!have_snap_ || replaying_) return;
  tick_samples_.emplace_back(now_s, snap_.loop.ticks);
  while (tick_samples_.size() > 2 && tick_samples_.back().first - tick_samples_.front().first > 2.0) tick_samples_.pop_front();
  if (tick_samples_.size() >= 2) {
    const double dt = tick_samples_.back().first - tick_samples_.front().first;
    if (dt > 0.2) loop_rate_measured_hz_ = double(tick_samples_.back().second - tick_samples_.front().second) / dt;
  }
}

// [SECTION] The views --------------------------------------------------------------------

void SessionHost::show_views(ViewPanel& views) {
  if (!setup_) return;
  if (shown_map_ && *shown_map_ == views.map_serial()) return;
  const bool remote = observer_ && !observed_map_.data.empty();
  const core::HeightMap& surface = remote ? observed_map_ : setup_->sample.surface;
  if (om_.empty()) {
    std::vector<core::ParticleState> particles;
    for (std::size_t i = 0; !remote && i < setup_->sample.particles.size(); ++i) {
      const auto& p = setup_->sample.particles[i];
      particles.push_back({{p.x_m, p.y_m, p.z_m}, p.radius_m, int(i), false, false});
    }
    vision::OmOptions om;
    om.tip_m = Eigen::Vector2d(setup_->tip_x0_m, setup_->tip_y0_m);
    // Sub-micrometre samples are far below the OM's resolution: a field of
    // 640 px at 95 nm shows them as the flat substrate they sit on.
    om_ = vision::synthesize_om_image(surface, particles, om);
  }
  views.set_map(surface, om_);
  surface_z_min_m_ = *std::min_element(surface.data.begin(), surface.data.end());
  surface_z_max_m_ = *std::max_element(surface.data.begin(), surface.data.end());
  shown_map_ = views.map_serial();
}

core::Scene SessionHost::scene(bool trail) const {
  core::Scene scene;
  const SignalHistory& h = history_;
  if (h.size() == 0 || !setup_) return scene;
  // The tip: apex at the surface height plus the gap (the simulator's truth).
  // Eq. 4.3 exaggerates z by the sample's small height range, so a tip far
  // above would leave the view: its drawn height is capped a little above
  // the highest point, and the overlay prints the true gap.
  const double dz = std::max(surface_z_max_m_ - surface_z_min_m_, 1e-12);
  const auto shown_z = [&](std::size_t i) { return h.surface_m[i] + std::min(std::max(h.gap_m[i], 0.0), 0.6 * dz); };
  const std::size_t last = h.size() - 1;
  core::TipState tip;
  tip.apex_m = {h.tip_x_m[last], h.tip_y_m[last], shown_z(last)};
  tip.radius_m = setup_->params.tip.radius_m;
  tip.in_contact = h.contact[last] != 0;
  scene.tip = tip;
  // The trail: where the tip was over the last 5 s (tactile paths).
  if (trail) {
    const double t_end = h.t_s[last];
    scene.trail_duration_s = 5.0;
    const std::size_t begin = std::size_t(std::lower_bound(h.t_s.begin(), h.t_s.end(), t_end - 5.0) - h.t_s.begin());
    for (std::size_t i = begin; i <= last; i += 20)
      scene.trail.push_back({{h.tip_x_m[i], h.tip_y_m[i], shown_z(i)}, t_end - h.t_s[i]});
  }
  return scene;
}

void SessionHost::draw_gap_label(ImDrawList* dl, const ViewPanel& views) const {
  const auto tip = views.tip_pixel_3d();
  if (!tip || history_.size() == 0 || !setup_ || (!have_snap_ && !replaying_)) return;
  const double gap = history_.gap_m.back();
  const bool touching = history_.contact.back() != 0;
  const std::string g = touching ? "in contact" : "gap " + core::format_si(gap, "m", 3);
  const ImVec2 ts = ImGui::CalcTextSize(g.c_str());
  dl->AddRectFilled({tip->x + 12, tip->y - 10}, {tip->x + 20 + ts.x, tip->y - 6 + ts.y}, IM_COL32(0, 0, 0, 150), 3);
  dl->AddText({tip->x + 16, tip->y - 8}, IM_COL32(235, 240, 245, 255), g.c_str());
}

// [SECTION] Replays ----------------------------------------------------------------------

std::string SessionHost::begin_replay(const std::string& scenario, std::optional<double> alpha_p) {
  stop();
  const auto& all = training_scenarios();
  if (std::find(all.begin(), all.end(), scenario) != all.end()) {
    load_scenario(scenario, false);
    try {
      setup_ = std::make_unique<TrainingSetup>(make_training_setup(choices_, params_.params()));
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  if (alpha_p) history_.alpha_p = *alpha_p;
  replaying_ = true;
  replay_restart();
  have_snap_ = false;
  shown_map_.reset();
  return "";
}

void SessionHost::replay_row(const haptics::TeleopRecord& row, bool along_path) {
  history_.append(row);
  if (along_path) path_history_.append(row);
}

void SessionHost::replay_restart() {
  history_.clear();
  path_history_.clear();
}

void SessionHost::end_replay() {
  if (!replaying_) return;
  replaying_ = false;
  history_.clear();
  start();
}

// [SECTION] Recording --------------------------------------------------------------------

json::Value SessionHost::recording_meta(ModeKind mode) const {
  json::Value m;
  m["mode"] = mode_name(mode);
  if (setup_) {
    m["scenario"] = setup_->scenario.name;
    m["preset"] = setup_->params.preset;
    m["alpha_p"] = setup_->scaling.alpha_p;
    m["alpha_f"] = setup_->scaling.alpha_f;
    m["rate_hz"] = setup_->config.loop.rate_hz;
    m["params"] = physics::params_to_json(setup_->params);
  }
  m["controller"] = haptics::controller_name(choices_.controller);
  return m;
}

void SessionHost::start_recording(const std::string& path, ModeKind mode) {
  if (!live_) {
    host_.toast("no session to record", true);
    return;
  }
  try {
    live_->start_recording(path, recording_meta(mode));
    host_.toast("recording to " + path);
  } catch (const FileError& e) {
    host_.toast(e.what(), true);
  }
}

void SessionHost::record_from_start(const std::string& path, ModeKind mode) {
  adopt_opening(true);  // the session from its first loop row: after a rig's approach
  if (!live_) throw InputError("--record " + path + ": no session to record (" + error_ + ")");
  live_->start_recording(path, recording_meta(mode), true);
}

void SessionHost::stop_recording() {
  if (!recording()) return;
  const std::string path = live_->recording_path();
  const auto n = live_->recorded_samples();
  live_->stop_recording();
  host_.toast("recorded " + std::to_string(n) + " ticks to " + path + " (telenano replay " + path + ")");
}

// [SECTION] The session panel --------------------------------------------------------------

namespace {

bool input_si(const char* label, double& value, const char* unit, double min, double max, const char* format = "%.4g") {
  ImGui::SetNextItemWidth(110);
  double v = value;
  const bool changed = ImGui::InputDouble(label, &v, 0, 0, format, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  ImGui::TextDisabled("%s", unit);
  if (changed && std::isfinite(v)) value = std::clamp(v, min, max);
  return changed;
}

const char* contact_model_label(physics::ContactModelKind k) {
  switch (k) {
    case physics::ContactModelKind::hertz: return "Hertz";
    case physics::ContactModelKind::dmt: return "DMT";
    case physics::ContactModelKind::jkr: return "JKR";
    case physics::ContactModelKind::md: return "Maugis-Dugdale";
  }
  return "?";
}

}  // namespace

void SessionHost::set_scaling(const haptics::LinearScaling& s) {
  choices_.custom_scaling = s;
  setup_->scaling = s;
  history_.alpha_p = s.alpha_p;
  post({haptics::LoopCommand::Kind::SetScaling, s.alpha_p, s.alpha_f});
}

void SessionHost::controls(bool tactile) {
  UiProbe& probe = host_.probe();
  // Scenario (the thesis experiment the session starts from).
  ImGui::TextDisabled("scenario");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  const std::string current = setup_ ? setup_->scenario.name : choices_.scenario;
  if (ImGui::BeginCombo("##scenario", current.c_str())) {
    for (const auto& s : training_scenarios()) {
      if ((s.rfind("tactile", 0) == 0) != tactile) continue;
      if (ImGui::Selectable(s.c_str(), s == current)) load_scenario(s);
    }
    ImGui::EndCombo();
  }
  probe.item("scenario");

  // Controller and gains (a restart applies them).
  ImGui::TextDisabled("controller");
  ImGui::SameLine(110);
  bool restart = false;
  if (ImGui::RadioButton("FRS", choices_.controller == haptics::ControllerKind::ForceReflectingServo)) {
    choices_.controller = haptics::ControllerKind::ForceReflectingServo;
    restart = true;
  }
  ImGui::SameLine();
  if (ImGui::RadioButton("VI", choices_.controller == haptics::ControllerKind::VirtualImpedance)) {
    choices_.controller = haptics::ControllerKind::VirtualImpedance;
    restart = true;
  }
  probe.item("controller");
  if (choices_.controller == haptics::ControllerKind::VirtualImpedance) {
    restart |= input_si("M_v", choices_.vi.M_v_kg, "kg", 1e-4, 100);
    restart |= input_si("B_v", choices_.vi.B_v_N_s_per_m, "N s/m", 0, 1e4);
    restart |= input_si("K_v", choices_.vi.K_v_N_per_m, "N/m", 0, 1e5);
    restart |= input_si("K_f", choices_.vi.K_f, "", 0, 1e3);
  } else {
    restart |= input_si("K_p", choices_.frs.K_p, "", 0, 1e3);
    restart |= input_si("K_v", choices_.frs.K_v_s, "s", 0, 10);
    restart |= input_si("K_f", choices_.frs.K_f, "", 0, 1e3);
  }
  // Contact model.
  ImGui::TextDisabled("contact");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##contact", contact_model_label(choices_.contact_model))) {
    for (auto k : {physics::ContactModelKind::hertz, physics::ContactModelKind::dmt, physics::ContactModelKind::jkr,
                   physics::ContactModelKind::md})
      if (ImGui::Selectable(contact_model_label(k), k == choices_.contact_model)) choices_.contact_model = k, restart = true;
    ImGui::EndCombo();
  }
  probe.item("contact_model");
  if (!tactile) {
    double gap = choices_.initial_gap_m > 0 ? choices_.initial_gap_m : (setup_ ? setup_->config.slave.initial_gap_m : 0);
    if (input_si("start gap", gap, "m", 1e-10, 50e-6, "%.3g")) choices_.initial_gap_m = gap, restart = true;
  }

  // Scaling: the rule, the factors (live: no restart needed).
  ImGui::Separator();
  ImGui::TextDisabled("scaling");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##rule", scaling_rule_label(choices_.scaling_rule))) {
    for (auto k : {ScalingRuleKind::scenario, ScalingRuleKind::structural, ScalingRuleKind::surface, ScalingRuleKind::heuristic,
                   ScalingRuleKind::custom})
      if (ImGui::Selectable(scaling_rule_label(k), k == choices_.scaling_rule)) {
        choices_.scaling_rule = k;
        if (setup_)
          set_scaling(k == ScalingRuleKind::scenario ? setup_->scenario.scaling
                                                     : scaling_for_rule(k, setup_->scaling_report, choices_.custom_scaling));
      }
    ImGui::EndCombo();
  }
  probe.item("scaling_rule");
  haptics::LinearScaling s = setup_ ? setup_->scaling : choices_.custom_scaling;
  bool scaling_changed = false;
  if (choices_.scaling_rule == ScalingRuleKind::custom) {
    scaling_changed |= input_si("α_p", s.alpha_p, "m/m", 1e-15, 1e3, "%.3g");
    scaling_changed |= input_si("α_f", s.alpha_f, "N/N", 1e-3, 1e18, "%.3g");
  } else {
    ImGui::Text("α_p = %.3g   α_f = %.3g", s.alpha_p, s.alpha_f);
  }
  if (scaling_changed && setup_) set_scaling(s);
  if (setup_) {
    const auto& r = setup_->scaling_report;
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("Goldfarb L = %.3g; heuristic α_f = %.3g (Eq. 5.3)", r.L, r.heuristic.alpha_f);
    ImGui::PopTextWrapPos();
  }
  bool damping = setup_ && setup_->config.teleop.safety.passivity_damping;
  if (ImGui::Checkbox("passivity damping", &damping) && setup_) {
    setup_->config.teleop.safety.passivity_damping = damping;
    post({haptics::LoopCommand::Kind::SetPassivityDamping, damping ? 1.0 : 0.0});
  }

  ImGui::Separator();
  if (ImGui::Button("Restart session", {-1, 0}) || restart) start();
  probe.item("restart");
  if (live_) {
    ImGui::TextDisabled("loop: %s", live_->session().scheduling().c_str());
    if (!live_->session().device_message().empty()) ImGui::TextWrapped("%s", live_->session().device_message().c_str());
  }
  if (setup_)
    for (const auto& note : setup_->scenario.notes) {
      ImGui::PushTextWrapPos(0);
      ImGui::TextDisabled("• %s", note.c_str());
      ImGui::PopTextWrapPos();
    }
}

MasterView SessionHost::master_view() const {
  MasterView v;
  if (history_.size() > 0) {
    const std::size_t i = history_.size() - 1;
    v.position_m = history_.master_x_m[i];
    v.operator_force_N = history_.master_F_N[i];
    v.alpha_f_slave_F_N = history_.alpha_f_slave_F_N[i];
    v.contact = history_.contact[i] != 0;
  }
  if (setup_) v.travel_m = 0.5 * (setup_->config.master.max_position_m - setup_->config.master.min_position_m);
  v.cursor_m = have_snap_ ? snap_.cursor_m : v.position_m;
  return v;
}

Plot& SessionHost::positions_plot() {
  plot_positions_.series.resize(2);
  plot_positions_.series[0] = {"x_m", "x_m_m", colors::master, history_.t_s, history_.master_x_m, true};
  plot_positions_.series[1] = {"x_s/α_p", "stage_z_over_alpha_p_m", colors::slave, history_.t_s,
                               history_.stage_z_over_alpha_p_m};
  plot_positions_.markers.clear();
  for (double t : history_.contact_times_s) plot_positions_.markers.push_back({t, colors::contact, "contact"});
  return plot_positions_;
}

Plot& SessionHost::forces_plot() {
  plot_forces_.series.resize(2);
  plot_forces_.series[0] = {"F_m", "F_m_N", colors::master, history_.t_s, history_.master_F_N, true};
  plot_forces_.series[1] = {"α_f·F_s", "alpha_f_F_s_N", colors::slave, history_.t_s, history_.alpha_f_slave_F_N};
  plot_forces_.markers.clear();
  for (double t : history_.contact_times_s) plot_forces_.markers.push_back({t, colors::contact, "contact"});
  return plot_forces_;
}

// [SECTION] Actions ---------------------------------------------------------------------------

std::optional<std::string> SessionHost::action(const std::string& name, const std::vector<std::string>& args) {
  if (name == "scenario") {
    if (replaying_) return "a scenario cannot load during a replay (`do live` first)";
    load_scenario(args[0]);
    host_.switch_mode(host_.active_mode());
  } else if (name == "finger") {
    hold_finger(action_number(args, 0));
  } else if (name == "release") {
    master_.release();
  } else if (name == "slave") {
    // As Connect in the chooser: a slave that cannot be opened is error(), not a script error.
    if (args[0] == "disconnect") disconnect();
    else connect(args[0]);
  } else if (name == "reset-faults") {
    post({haptics::LoopCommand::Kind::ResetFaults});
  } else if (name == "controller") {
    choices_.controller = args[0] == "vi" ? haptics::ControllerKind::VirtualImpedance : haptics::ControllerKind::ForceReflectingServo;
    start();
  } else if (name == "set") {
    for (const auto& kv : args) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) return "set needs key=value";
      const std::string why = params_.set_value(kv.substr(0, eq), kv.substr(eq + 1));
      if (!why.empty()) return why;
    }
    start();
  } else {
    return std::nullopt;
  }
  return "";
}

}  // namespace telenano::app::gui
