// [SECTION] Sessions, the signal history, recording and replay.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/gui/app.hpp"
#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::app::gui {

namespace fs = std::filesystem;

// [SECTION] Histories ---------------------------------------------------------------

void SignalHistory::clear() {
  const double a = alpha_p;
  *this = SignalHistory{};
  alpha_p = a;
}

void SignalHistory::append(const haptics::TeleopRecord& r) {
  if (!contact.empty() && r.contact && !contact.back()) contact_times.push_back(r.t_s);
  if (contact.empty() && r.contact) contact_times.push_back(r.t_s);
  t.push_back(r.t_s);
  x_m.push_back(r.master_x_m);
  // The stage's own position (the simulator's truth; a rig reports its
  // sensor): the LVDT reading x_s carries 10 nm steps and 20 nm of noise,
  // 5 um each at alpha_p = 4e-3, which would bury the plot.
  x_s_over_alpha_p.push_back(alpha_p > 0 ? r.stage_z_m / alpha_p : NAN);
  F_m.push_back(r.master_F_N);
  alpha_f_F_s.push_back(r.alpha_f_slave_F_N);
  F_s.push_back(r.slave_F_N);
  gap.push_back(r.gap_m);
  tip_x.push_back(r.tip_x_m);
  tip_y.push_back(r.tip_y_m);
  surface.push_back(r.surface_height_m);
  stage_z.push_back(r.stage_z_m);
  alpha_p_x_m.push_back(r.alpha_p_master_x_m);
  contact.push_back(r.contact ? 1 : 0);
}

void SignalHistory::trim(std::size_t keep) {
  if (t.size() <= keep + keep / 4) return;  // drop in blocks, not every frame
  const long drop = long(t.size() - keep);
  for (auto* v : {&t, &x_m, &x_s_over_alpha_p, &F_m, &alpha_f_F_s, &F_s, &gap, &tip_x, &tip_y, &surface, &stage_z,
                  &alpha_p_x_m})
    v->erase(v->begin(), v->begin() + drop);
  contact.erase(contact.begin(), contact.begin() + drop);
  const double t0 = t.front();
  contact_times.erase(contact_times.begin(),
                      std::lower_bound(contact_times.begin(), contact_times.end(), t0));
}

void PathHistory::append(const haptics::TeleopRecord& r) {
  if (!started && start_m && std::hypot(r.tip_x_m - start_m->x(), r.tip_y_m - start_m->y()) > 1e-12) return;
  const double ds = started ? std::hypot(r.tip_x_m - last_x, r.tip_y_m - last_y) : 0.0;
  started = true;
  last_x = r.tip_x_m, last_y = r.tip_y_m;
  s.push_back((s.empty() ? 0.0 : s.back()) + ds);
  surface.push_back(r.surface_height_m);
  alpha_p_x_m.push_back(r.alpha_p_master_x_m);
  stage_z.push_back(r.stage_z_m);
  alpha_f_F_s.push_back(r.alpha_f_slave_F_N);
  F_m.push_back(r.master_F_N);
}

// [SECTION] Sessions -----------------------------------------------------------------

void GuiApp::load_scenario(const std::string& scenario, bool start) {
  choices_ = scenario_choices(scenario);
  const std::string why = params_.load_file(scenario_preset(scenario), scenario_overrides(scenario));
  if (!why.empty()) session_error_ = why;
  training_views_shown_ = false;
  training_om_ = core::Image{};
  if (start) start_session();
}

void GuiApp::start_session() {
  stop_session();
  session_error_.clear();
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
    if (new_sample) training_om_ = core::Image{}, training_views_shown_ = false;
    history_.alpha_p = setup_->scaling.alpha_p;
    // A new sample starts at its Eq. 5.6 limit; a restart keeps a slower choice.
    if (new_sample || path_speed_m_per_s_ <= 0 || path_speed_m_per_s_ > setup_->speed_limit_m_per_s)
      path_speed_m_per_s_ = setup_->speed_limit_m_per_s;
    if (setup_->tactile) master_.set_held_force(held_force_N_);
    live_ = std::make_unique<haptics::LiveSession>(setup_->params, setup_->config);
    // The loop logs the lateral position it was last told: tell it where the tip is.
    live_->post({haptics::LoopCommand::Kind::SetTipXY, setup_->tip_x0_m, setup_->tip_y0_m});
    params_.mark_applied();
  } catch (const std::exception& e) {
    session_error_ = e.what();
    live_.reset();
  }
  if (mode_ != Mode::viewer) show_training_views();
}

void GuiApp::stop_session() {
  if (live_ && live_->recording()) stop_recording();
  live_.reset();
}

void GuiApp::show_training_views() {
  if (!setup_) return;
  if (training_views_shown_) return;
  const core::HeightMap& surface = setup_->sample.surface;
  if (training_om_.empty()) {
    std::vector<core::ParticleState> particles;
    for (std::size_t i = 0; i < setup_->sample.particles.size(); ++i) {
      const auto& p = setup_->sample.particles[i];
      particles.push_back({{p.x_m, p.y_m, p.z_m}, p.radius_m, int(i), false, false});
    }
    vision::OmOptions om;
    om.tip_m = Eigen::Vector2d(setup_->tip_x0_m, setup_->tip_y0_m);
    // Sub-micrometre samples are far below the OM's resolution: a field of
    // 640 px at 95 nm shows them as the flat substrate they sit on.
    training_om_ = vision::synthesize_om_image(surface, particles, om);
  }
  views_->set_map(surface, training_om_);
  surface_z_min_ = *std::min_element(surface.data.begin(), surface.data.end());
  surface_z_max_ = *std::max_element(surface.data.begin(), surface.data.end());
  training_views_shown_ = true;
}

void GuiApp::pull_signals() {
  if (!live_) return;
  if (live_->latest(snap_)) have_snap_ = true;
  std::vector<haptics::TeleopRecord> fresh;
  live_->copy_since(next_row_, fresh);
  if (have_snap_ && snap_.alpha_p > 0) history_.alpha_p = snap_.alpha_p;
  const bool following = live_->following_path();
  for (const auto& r : fresh) {
    history_.append(r);
    if (following || (path_history_.started && live_->path_progress() < 1.0)) path_history_.append(r);
  }
  history_.trim(haptics::LiveSession::kHistoryRows);
  // The finger pushes with what the master widget says (touch and tactile).
  if (mode_ != Mode::viewer) live_->set_finger_force(master_.finger_force_N());
}

void GuiApp::update_loop_rates(double now_s) {
  if (!have_snap_ || replay_) return;
  tick_samples_.emplace_back(now_s, snap_.loop.ticks);
  while (tick_samples_.size() > 2 && tick_samples_.back().first - tick_samples_.front().first > 2.0) tick_samples_.pop_front();
  if (tick_samples_.size() >= 2) {
    const double dt = tick_samples_.back().first - tick_samples_.front().first;
    if (dt > 0.2) loop_rate_measured_hz_ = double(tick_samples_.back().second - tick_samples_.front().second) / dt;
  }
}

void GuiApp::set_mode(Mode mode) {
  const bool tactile_scenario = setup_ && setup_->tactile;
  if (mode_ == Mode::push && mode != Mode::push) push_leave();
  mode_ = mode;
  if (mode == Mode::push) {
    push_enter();
    return;
  }
  if (mode == Mode::viewer) {
    show_viewer_channel();
    return;
  }
  if (replay_) {
    show_training_views();
    return;
  }
  if (mode == Mode::tactile && !tactile_scenario) load_scenario("tactile-grating");
  else if (mode == Mode::touch && tactile_scenario) load_scenario("touch-si");
  else if (!live_ && session_error_.empty()) start_session();
  show_training_views();
}

core::Scene GuiApp::live_scene() const {
  core::Scene scene;
  if (history_.size() == 0 || !setup_) return scene;
  // The tip: apex at the surface height plus the gap (the simulator's truth).
  // Eq. 4.3 exaggerates z by the sample's small height range, so a tip far
  // above would leave the view: its drawn height is capped a little above
  // the highest point, and the overlay prints the true gap.
  const double dz = std::max(surface_z_max_ - surface_z_min_, 1e-12);
  const auto shown_z = [&](std::size_t i) {
    return history_.surface[i] + std::min(std::max(history_.gap[i], 0.0), 0.6 * dz);
  };
  const std::size_t last = history_.size() - 1;
  core::TipState tip;
  tip.apex_m = {history_.tip_x[last], history_.tip_y[last], shown_z(last)};
  tip.radius_m = setup_->params.tip.radius_m;
  tip.in_contact = history_.contact[last] != 0;
  scene.tip = tip;
  // The trail: where the tip was over the last 5 s (tactile paths).
  if (mode_ == Mode::tactile) {
    const double t_end = history_.t[last];
    scene.trail_duration_s = 5.0;
    const std::size_t begin =
        std::size_t(std::lower_bound(history_.t.begin(), history_.t.end(), t_end - 5.0) - history_.t.begin());
    for (std::size_t i = begin; i <= last; i += 20)
      scene.trail.push_back({{history_.tip_x[i], history_.tip_y[i], shown_z(i)}, t_end - history_.t[i]});
  }
  return scene;
}

// [SECTION] Recording ------------------------------------------------------------------

json::Value GuiApp::recording_meta() const {
  json::Value m;
  m["mode"] = mode_name(mode_);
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

void GuiApp::start_recording(const std::string& path) {
  if (!live_) {
    toast("no session to record", true);
    return;
  }
  try {
    live_->start_recording(path, recording_meta());
    toast("recording to " + path);
  } catch (const FileError& e) {
    toast(e.what(), true);
  }
}

void GuiApp::stop_recording() {
  if (!live_ || !live_->recording()) return;
  const std::string path = live_->recording_path();
  const auto n = live_->recorded_samples();
  live_->stop_recording();
  toast("recorded " + std::to_string(n) + " ticks to " + path + " (telenano replay " + path + ")");
}

// [SECTION] Replay ---------------------------------------------------------------------

std::string GuiApp::open_replay(const std::string& path) {
  std::unique_ptr<haptics::Recording> rec;
  try {
    rec = std::make_unique<haptics::Recording>(haptics::read_recording(path));
  } catch (const FileError& e) {
    return e.what();
  }
  if (rec->samples.empty()) return path + ": the recording holds no samples";
  // The views of the recorded scenario; the live session stops meanwhile.
  const json::Value* scenario = rec->header.find("scenario");
  const json::Value* mode = rec->header.find("mode");
  if (mode_ == Mode::push) {
    push_leave();
    mode_ = Mode::touch;  // a recording replays a teleoperation mode
  }
  stop_session();
  if (scenario && scenario->is_string()) {
    const auto& all = training_scenarios();
    if (std::find(all.begin(), all.end(), scenario->as_string()) != all.end()) {
      load_scenario(scenario->as_string(), false);
      try {
        setup_ = std::make_unique<TrainingSetup>(make_training_setup(choices_, params_.params()));
      } catch (const std::exception& e) {
        return e.what();
      }
    }
  }
  if (mode && mode->is_string())
    if (auto m = parse_mode(mode->as_string()); m && *m != Mode::viewer && *m != Mode::push) mode_ = *m;
  if (const json::Value* a = rec->header.find("alpha_p"); a && a->is_number()) history_.alpha_p = a->as_number();
  if (!rec->tail.empty()) toast("recording ends early: " + rec->tail, true);
  replay_ = std::move(rec);
  replay_path_ = path;
  replay_index_ = 0;
  replay_t_ = replay_->samples.front().t_s;
  replay_wall_ = now_s_;
  replay_paused_ = false;
  history_.clear();
  path_history_.clear();
  have_snap_ = false;
  training_views_shown_ = false;
  show_training_views();
  return "";
}

void GuiApp::close_replay() {
  if (!replay_) return;
  replay_.reset();
  history_.clear();
  start_session();
}

void GuiApp::advance_replay(double now_s) {
  const double dt = now_s - replay_wall_;
  replay_wall_ = now_s;
  if (!replay_paused_) replay_t_ += dt * replay_speed_;
  const auto& samples = replay_->samples;
  while (replay_index_ < samples.size() && samples[replay_index_].t_s <= replay_t_) {
    const auto& r = samples[replay_index_++];
    history_.append(r);
    if (mode_ == Mode::tactile) path_history_.append(r);
  }
  history_.trim(haptics::LiveSession::kHistoryRows);
  if (replay_index_ >= samples.size()) replay_t_ = samples.back().t_s, replay_paused_ = true;
}

void GuiApp::replay_controls() {
  const auto& samples = replay_->samples;
  const double t0 = samples.front().t_s, t1 = samples.back().t_s;
  ImGui::PushStyleColor(ImGuiCol_ChildBg, IM_COL32(40, 52, 70, 255));
  ImGui::BeginChild("##replay", {0, 118}, true);
  ImGui::TextUnformatted(("Replaying " + fs::path(replay_path_).filename().string()).c_str());
  ImGui::ProgressBar(float((replay_t_ - t0) / std::max(t1 - t0, 1e-9)), {-1, 0},
                     (std::to_string(int(replay_t_ - t0)) + " / " + std::to_string(int(t1 - t0)) + " s").c_str());
  for (double speed : {1.0, 2.0, 5.0, 10.0}) {
    char label[16];
    std::snprintf(label, sizeof label, "%g×", speed);
    const bool active = replay_speed_ == speed;
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_TabActive));
    if (ImGui::Button(label)) replay_speed_ = speed;
    if (active) ImGui::PopStyleColor();
    ImGui::SameLine();
  }
  if (ImGui::Button(replay_paused_ ? "Play" : "Pause")) replay_paused_ = !replay_paused_;
  ImGui::SameLine();
  if (ImGui::Button("Restart")) {
    replay_index_ = 0, replay_t_ = t0, replay_paused_ = false;
    history_.clear();
    path_history_.clear();
  }
  if (ImGui::Button("Back to live", {-1, 0})) close_replay();
  probe_.item("back_to_live");
  ImGui::EndChild();
  ImGui::PopStyleColor();
}

}  // namespace telenano::app::gui
