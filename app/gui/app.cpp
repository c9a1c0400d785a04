// [SECTION] The frame: layout, top bar, fault banner, readouts, screenshots,
// toasts and the script's actions. The modes live in app_touch.cpp,
// app_tactile.cpp, app_viewer.cpp and app_push.cpp; sessions and replay in
// app_session.cpp.
#include "app/gui/app.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "app/edge/assets.hpp"
#include "app/edge/height_file.hpp"
#include "app/edge/png_file.hpp"
#include "app/gui/style.hpp"
#include "app/gui/window.hpp"
#include "haptics/control/safety.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace fs = std::filesystem;

namespace {
constexpr float kTopBarHeight = 42, kBannerHeight = 36, kLeftWidth = 360, kStatusHeight = 28;
constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                         ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus;

void place(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos({x, y});
  ImGui::SetNextWindowSize({std::max(w, 1.f), std::max(h, 1.f)});
}

std::string fault_list(std::uint32_t bits) {
  std::string s;
  for (std::size_t k = 0; k < haptics::kFaultKinds; ++k)
    if (bits & (1u << k)) s += (s.empty() ? "" : ", ") + std::string(haptics::fault_name(k));
  return s;
}
}  // namespace

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::touch: return "tele-touch";
    case Mode::tactile: return "tactile";
    case Mode::viewer: return "viewer";
    case Mode::push: return "push";
  }
  return "?";
}

std::optional<Mode> parse_mode(const std::string& name) {
  if (name == "tele-touch" || name == "touch") return Mode::touch;
  if (name == "tactile") return Mode::tactile;
  if (name == "viewer" || name == "file-viewer") return Mode::viewer;
  if (name == "push" || name == "pushing") return Mode::push;
  return std::nullopt;
}

GuiApp::GuiApp(GuiWindow& window, const GuiOptions& options)
    : window_(window),
      options_(options),
      params_(edge::assets_dir() + "/params"),
      plot_positions_("positions", {"t", "s"}, {"x", "m"}),
      plot_forces_("forces", {"t", "s"}, {"F", "N"}),
      plot_curve_("F_s(h) near the sample", {"h", "m"}, {"F_s", "N"}),
      plot_path_height_("heights along the path", {"s", "m"}, {"z", "m"}),
      plot_path_force_("force along the path", {"s", "m"}, {"F", "N"}),
      plot_profile_("profile", {"s", "m"}, {"z", "m"}),
      plot_push_("deflection during the push (Steps 8-10)", {"t", "s"}, {"ζ_z", "V"}) {
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  for (Plot* p : {&plot_positions_, &plot_forces_, &plot_curve_, &plot_path_height_, &plot_path_force_, &plot_profile_, &plot_push_})
    p->export_dir = options_.out_dir;
  plot_positions_.follow_window = plot_forces_.follow_window = 10;
  views_ = std::make_unique<ViewPanel>();
  replay_speed_ = options_.replay_speed;

  const Mode mode = parse_mode(options_.mode).value_or(Mode::touch);
  const std::string scenario =
      !options_.scenario.empty() ? options_.scenario : (mode == Mode::tactile ? "tactile-grating" : "touch-si");
  mode_ = mode == Mode::push ? Mode::touch : mode;  // the training session exists for the other modes
  load_scenario(scenario);
  if (!options_.file.empty()) {
    const std::string why = open_file(options_.file);
    if (!why.empty()) toast(why, true);
    mode_ = Mode::viewer;
  }
  set_mode(options_.file.empty() ? mode : mode_);
  if (!options_.record.empty()) {
    // --record: the session from its first loop row, or exit 2 saying why.
    if (!live_) throw InputError("--record " + options_.record + ": no session to record (" + session_error_ + ")");
    live_->start_recording(options_.record, recording_meta(), true);
  }
  if (!options_.replay.empty()) {
    const std::string why = open_replay(options_.replay);
    if (!why.empty()) throw InputError(why);
  }
}

GuiApp::~GuiApp() { stop_session(); }

std::string GuiApp::out_path(const std::string& stem, const std::string& extension) const {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return (fs::path(options_.out_dir) / (stem + "-" + stamp + "." + extension)).string();
}

void GuiApp::toast(const std::string& text, bool error) {
  if (in_script_action_ && !error) return;
  toasts_.push_back({text, error, now_s_ + (error ? 8.0 : 4.0)});
}

// [SECTION] Frame ------------------------------------------------------------------

void GuiApp::frame(double now_s) {
  now_s_ = now_s;
  if (started_s_ < 0) started_s_ = now_s;
  ++frames_;
  frame_times_.push_back(now_s);
  while (frame_times_.size() > 2 && frame_times_.back() - frame_times_.front() > 2.0) frame_times_.pop_front();
  if (frame_times_.size() >= 2)
    fps_ = double(frame_times_.size() - 1) / std::max(frame_times_.back() - frame_times_.front(), 1e-9);
  frame_ms_ = last_frame_s_ > 0 ? 1e3 * (now_s - last_frame_s_) : 0;
  last_frame_s_ = now_s;
  probe_.begin_frame();

  if (replay_) advance_replay(now_s);
  else pull_signals();
  if (mode_ == Mode::push) push_pull();
  update_loop_rates(now_s);

  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float W = vp->Size.x, H = vp->Size.y - kStatusHeight;
  top_bar(kTopBarHeight);
  status_bar(H, kStatusHeight);
  float y = kTopBarHeight;
  const std::uint32_t latched = have_snap_ && !replay_ ? snap_.latched_faults : 0;
  if (latched || !session_error_.empty()) {
    fault_banner(y, kBannerHeight);
    y += kBannerHeight;
  }
  // Pushing: the OM panel is the touch panel, so the views take more room.
  const float views_h = std::floor((H - y) * (mode_ == Mode::push ? 0.72f : 0.58f));

  // Left: the mode's controls.
  place(0, y, kLeftWidth, H - y);
  ImGui::Begin("##controls", nullptr, kPanelFlags & ~ImGuiWindowFlags_NoScrollbar);
  if (replay_) replay_controls();
  switch (mode_) {
    case Mode::touch: touch_controls(); break;
    case Mode::tactile: tactile_controls(); break;
    case Mode::viewer: viewer_controls(); break;
    case Mode::push: push_controls(); break;
  }
  ImGui::End();

  // The views, laid out as `telenano snapshot --view composite` lays them.
  place(kLeftWidth, y, W - kLeftWidth, views_h);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {0, 0});
  ImGui::Begin("##views", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollWithMouse);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  core::Scene scene = mode_ == Mode::viewer ? core::Scene{} : mode_ == Mode::push ? push_scene() : live_scene();
  views_->view2d.profile_m = mode_ == Mode::viewer ? profile_m_ : std::nullopt;
  views_->view2d.traces_m.clear();
  if (mode_ == Mode::tactile && path_m_.size() >= 2) views_->view2d.traces_m.push_back(path_m_);
  const ViewInput2D input = views_->draw(avail, scene);
  if (mode_ == Mode::tactile) tactile_views_input(input);
  if (mode_ == Mode::viewer) viewer_views_input(input);
  if (mode_ == Mode::push) push_views_input(input);
  // A click on the 2-D view, or on the surface in the 3-D view, moves the
  // tip there (tele-touch; tactile while no path is being followed).
  std::optional<Eigen::Vector2d> tip_target_m = mode_ == Mode::touch ? input.clicked_m : std::nullopt;
  if (input.clicked_3d && (mode_ == Mode::touch || (mode_ == Mode::tactile && !(live_ && live_->following_path()))))
    tip_target_m = input.clicked_3d->position_m.head<2>();
  if (tip_target_m && live_ && !replay_)
    live_->post({haptics::LoopCommand::Kind::SetTipXY, tip_target_m->x(), tip_target_m->y()});
  // Panel names and the tip's gap (the z exaggeration of Eq. 4.3 would put a
  // far tip off screen: it is drawn at most a little above the surface).
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const auto label = [&](const ImVec4& r, const char* text) {
    const ImVec2 ts = ImGui::CalcTextSize(text);
    dl->AddRectFilled({r.x + 6, r.y + 6}, {r.x + 14 + ts.x, r.y + 10 + ts.y}, IM_COL32(0, 0, 0, 120), 3);
    dl->AddText({r.x + 10, r.y + 8}, IM_COL32(220, 225, 230, 255), text);
  };
  label(views_->rect_3d(), "3-D  Nano Visulator");
  label(views_->rect_2d(), mode_ == Mode::tactile  ? "2-D  (drag to draw the path)"
                          : mode_ == Mode::viewer ? "2-D  (drag: profile)"
                          : mode_ == Mode::push   ? "2-D  (particles: image and model)"
                                                  : "2-D  (click: move the tip)");
  if (mode_ == Mode::push) push_overlay(dl);
  label(views_->rect_om(), mode_ == Mode::push ? (push_line_targets_ ? "OM  click particles, drag the target line"
                                                                     : "OM  click a particle, then its target")
                                               : "OM  optical microscope");
  if (auto tip = views_->tip_pixel_3d(); tip && scene.tip && mode_ != Mode::viewer && mode_ != Mode::push && (have_snap_ || replay_)) {
    const double gap = history_.gap.empty() ? 0.0 : history_.gap.back();
    const bool touching = !history_.contact.empty() && history_.contact.back();
    const std::string g = touching ? "in contact" : "gap " + core::format_si(gap, "m", 3);
    const ImVec2 ts = ImGui::CalcTextSize(g.c_str());
    dl->AddRectFilled({tip->x + 12, tip->y - 10}, {tip->x + 20 + ts.x, tip->y - 6 + ts.y}, IM_COL32(0, 0, 0, 150), 3);
    dl->AddText({tip->x + 16, tip->y - 8}, IM_COL32(235, 240, 245, 255), g.c_str());
  }
  probe_.rect("view3d", views_->rect_3d());
  probe_.rect("view2d", views_->rect_2d());
  probe_.rect("om", views_->rect_om());
  probe_.rect("om_image", views_->om_image_rect());
  if (auto t = views_->tip_pixel_3d()) probe_.value("tip_pixel_3d", json::Array{double(t->x), double(t->y)});
  if (auto t = views_->tip_pixel_2d()) probe_.value("tip_pixel_2d", json::Array{double(t->x), double(t->y)});
  if (scene.tip) probe_.value("tip_m", json::Array{scene.tip->apex_m.x(), scene.tip->apex_m.y(), scene.tip->apex_m.z()});
  if (const auto& h = input.hover_3d) {
    probe_.value("pick_3d_m", json::Array{h->position_m.x(), h->position_m.y(), h->position_m.z()});
    probe_.value("pick_3d_sample", json::Array{h->sample.x(), h->sample.y()});
    probe_.value("pick_3d_on_wall", h->on_wall);
  }
  if (views_->has_map()) probe_.value("map_pitch_m", json::Array{views_->map_info().dx_m(), views_->map_info().dy_m()});
  probe_.value("camera_azimuth_deg", views_->view3d.camera.azimuth_deg);
  probe_.value("camera_elevation_deg", views_->view3d.camera.elevation_deg);
  ImGui::End();
  ImGui::PopStyleVar();

  // Below the views: the plots.
  place(kLeftWidth, y + views_h, W - kLeftWidth, H - y - views_h);
  ImGui::Begin("##plots", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollWithMouse);
  const ImVec2 plots = ImGui::GetContentRegionAvail();
  switch (mode_) {
    case Mode::touch: touch_plots(plots); break;
    case Mode::tactile: tactile_plots(plots); break;
    case Mode::viewer: viewer_plots(plots); break;
    case Mode::push: push_plots(plots); break;
  }
  ImGui::End();

  // Floating: the parameter editor and the file browser.
  if (show_params_) {
    ImGui::SetNextWindowSize({560, 620}, ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowPos({kLeftWidth + 40, kTopBarHeight + 40}, ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Parameters", &show_params_)) {
      if (params_.draw(browser_)) {
        start_session();
        toast("session restarted with the edited parameters");
      }
    }
    ImGui::End();
  }
  if (browser_use_ != BrowserUse::none && browser_.is_open()) {
    if (auto path = browser_.draw()) {
      const BrowserUse use = browser_use_;
      browser_use_ = BrowserUse::none;
      std::string why;
      if (use == BrowserUse::open_file) why = open_file(path->string());
      if (use == BrowserUse::replay) why = open_replay(path->string());
      if (use == BrowserUse::save_export) {
        try {
          edge::save_height_file(viewer_map_, path->string());
          toast("exported " + path->string());
        } catch (const std::exception& e) {
          why = e.what();
        }
      }
      if (!why.empty()) toast(why, true);
    }
    if (!browser_.is_open()) browser_use_ = BrowserUse::none;
  }
  draw_toasts();

  // Readouts for the probe.
  probe_.value("mode", mode_name(mode_));
  probe_.value("fps", fps_);
  probe_.value("frames", static_cast<unsigned long long>(frames_));
  probe_.value("views_render_ms", views_->last_render_ms());
  probe_.value("replaying", replay_ != nullptr);
  probe_.value("contact_events", static_cast<unsigned long long>(history_.contact_times.size()));
  probe_.value("finger_N", master_.finger_force_N());
  if (have_snap_) {
    probe_.value("loop_rate_hz", snap_.loop.rate_hz);
    probe_.value("loop_measured_rate_hz", loop_rate_measured_hz_);
    probe_.value("loop_ticks", static_cast<unsigned long long>(snap_.loop.ticks));
    probe_.value("deadline_misses", static_cast<unsigned long long>(snap_.loop.deadline_misses));
    probe_.value("latched_faults", fault_list(snap_.latched_faults));
    probe_.value("contact", snap_.contact);
    probe_.value("F_m_N", snap_.master_F_N);
    probe_.value("F_s_N", snap_.slave_F_N);
    probe_.value("gap_m", snap_.gap_m);
  }
  if (live_) probe_.value("recording", live_->recording());
  if (mode_ == Mode::push) push_readouts();
}

// [SECTION] Top bar ----------------------------------------------------------------

void GuiApp::top_bar(float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  place(0, 0, vp->Size.x, height);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(20, 23, 27, 255));
  ImGui::Begin("##top", nullptr, kPanelFlags);
  ImGui::PushFont(window_.fonts().large);
  ImGui::TextColored({0.55f, 0.85f, 0.9f, 1.f}, "telenano");
  ImGui::PopFont();
  ImGui::SameLine(0, 18);
  // Modes.
  for (Mode m : {Mode::touch, Mode::tactile, Mode::viewer, Mode::push}) {
    const char* label = m == Mode::touch     ? "Tele-touch"
                        : m == Mode::tactile ? "Surface tactile"
                        : m == Mode::viewer  ? "File viewer"
                                             : "Pushing";
    const bool active = mode_ == m;
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_TabActive));
    if (ImGui::Button(label)) set_mode(m);
    if (active) ImGui::PopStyleColor();
    probe_.item(std::string("mode_") + mode_name(m));
    ImGui::SameLine();
  }
  ImGui::SameLine(0, 24);
  // Record, replay, screenshot.
  const bool recording = live_ && live_->recording();
  if (recording) ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(160, 40, 36, 255));
  std::string rec_label = recording ? "Stop recording" : "Record";
  if (recording) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "Stop recording (%.1f s)", double(live_->recorded_samples()) / std::max(1.0, snap_.loop.rate_hz));
    rec_label = buf;
  }
  if (replay_) ImGui::BeginDisabled();
  if (ImGui::Button((rec_label + "###record").c_str())) {
    if (recording) stop_recording();
    else start_recording(out_path("session", "tnrec"));
  }
  if (replay_) ImGui::EndDisabled();
  if (recording) ImGui::PopStyleColor();
  probe_.item("record");
  ImGui::SameLine();
  if (ImGui::Button("Replay...")) {
    browser_.open(FileBrowser::Mode::open, "Replay a recording", options_.out_dir, {".tnrec"});
    browser_use_ = BrowserUse::replay;
  }
  probe_.item("replay");
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) request_screenshot(out_path("telenano", "png"));
  probe_.item("screenshot");
  ImGui::SameLine();
  if (ImGui::Button("Parameters")) show_params_ = !show_params_;
  probe_.item("parameters");
  ImGui::End();
  ImGui::PopStyleColor();
}

void GuiApp::status_bar(float y, float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  place(0, y, vp->Size.x, height);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(20, 23, 27, 255));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {10, 3});
  ImGui::Begin("##status", nullptr, kPanelFlags);
  status_readouts();
  ImGui::End();
  ImGui::PopStyleVar();
  ImGui::PopStyleColor();
}

void GuiApp::status_readouts() {
  // Graphics rate, loop rate, jitter, misses, faults; the scheduling on the right.
  char fps[48], loop[64], jitter[48], misses[48];
  std::snprintf(fps, sizeof fps, "GUI %.1f fps", fps_);
  if (mode_ == Mode::push && !replay_) {
    const std::string s = push_status();
    std::snprintf(loop, sizeof loop, "%s", s.c_str());
    std::snprintf(jitter, sizeof jitter, "rig t = %.2f s", push_live_.sim_time_s);
    misses[0] = 0;
  } else if (replay_) {
    std::snprintf(loop, sizeof loop, "loop: replay %.3g×", replay_speed_);
    std::snprintf(jitter, sizeof jitter, "t = %.2f s", replay_t_);
    misses[0] = 0;
  } else if (have_snap_) {
    std::snprintf(loop, sizeof loop, "loop %.0f Hz (%.0f measured)", snap_.loop.rate_hz, loop_rate_measured_hz_);
    const double p99 = haptics::LoopStats::histogram_quantile(snap_.loop.period_error_histogram, 0.99);
    std::snprintf(jitter, sizeof jitter, "jitter p99 ≤ %s", core::format_si(p99, "s", 2).c_str());
    std::snprintf(misses, sizeof misses, "misses %llu", static_cast<unsigned long long>(snap_.loop.deadline_misses));
  } else {
    std::snprintf(loop, sizeof loop, "loop: not running");
    jitter[0] = misses[0] = 0;
  }
  const std::uint32_t faults = have_snap_ && !replay_ && mode_ != Mode::push ? (snap_.latched_faults | snap_.faults) : 0;
  const std::string fault_text = faults ? "faults: " + fault_list(faults) : "faults: none";
  ImGui::PushFont(window_.fonts().mono);
  const float spacing = 26;
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(fps);
  probe_.item("fps");
  ImGui::SameLine(0, spacing);
  ImGui::TextUnformatted(loop);
  probe_.item("loop_rate");
  ImGui::SameLine(0, spacing);
  ImGui::TextUnformatted(jitter);
  probe_.item("jitter");
  ImGui::SameLine(0, spacing);
  ImGui::TextUnformatted(misses);
  probe_.item("misses");
  ImGui::SameLine(0, spacing);
  ImGui::TextColored(faults ? ImVec4(1.f, 0.45f, 0.35f, 1.f) : ImVec4(0.45f, 0.8f, 0.5f, 1.f), "%s", fault_text.c_str());
  probe_.item("faults");
  // Right: what runs the loop, and the recording.
  std::string right;
  if (live_ && !replay_) right = live_->session().scheduling();
  if (live_ && live_->recording()) right = "● REC " + live_->recording_path() + "   " + right;
  if (!right.empty()) {
    const float w = ImGui::CalcTextSize(right.c_str()).x;
    ImGui::SameLine(0, spacing);
    ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - w));
    ImGui::TextDisabled("%s", right.c_str());
  }
  ImGui::PopFont();
}

void GuiApp::fault_banner(float y, float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  place(0, y, vp->Size.x, height);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, colors::fault_banner);
  ImGui::Begin("##banner", nullptr, kPanelFlags);
  ImGui::AlignTextToFramePadding();
  if (!session_error_.empty()) {
    ImGui::TextUnformatted(("The session could not start: " + session_error_).c_str());
  } else {
    const std::uint32_t latched = snap_.latched_faults;
    std::string what = "FAULT latched: " + fault_list(latched);
    if (latched & haptics::kFaultsZeroingForce) what += " — the master force is zeroed and the stage holds";
    if (latched & haptics::kFaultDeflectionSaturated) what += " — the deflection saturated: the approach stopped";
    ImGui::TextUnformatted(what.c_str());
    ImGui::SameLine();
    if (ImGui::Button("Reset faults") && live_) live_->post({haptics::LoopCommand::Kind::ResetFaults});
    probe_.item("reset_faults");
  }
  probe_.rect("fault_banner", {0, y, vp->Size.x, y + height});
  ImGui::End();
  ImGui::PopStyleColor();
}

void GuiApp::draw_toasts() {
  toasts_.erase(std::remove_if(toasts_.begin(), toasts_.end(), [&](const Toast& t) { return t.until_s < now_s_; }),
                toasts_.end());
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  float y = vp->Size.y - kStatusHeight - 10;
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  for (auto it = toasts_.rbegin(); it != toasts_.rend(); ++it) {
    const ImVec2 ts = ImGui::CalcTextSize(it->text.c_str(), nullptr, false, 520);
    const ImVec2 p1{vp->Size.x - 12, y}, p0{p1.x - ts.x - 20, y - ts.y - 14};
    dl->AddRectFilled(p0, p1, it->error ? IM_COL32(120, 30, 28, 235) : IM_COL32(30, 60, 66, 235), 4);
    dl->AddText(nullptr, 0, {p0.x + 10, p0.y + 7}, IM_COL32(240, 240, 240, 255), it->text.c_str(), nullptr, 520);
    y = p0.y - 8;
  }
}

// [SECTION] Screenshots ---------------------------------------------------------------

void GuiApp::request_screenshot(const std::string& path, std::optional<ImVec4> crop, bool quiet) {
  shots_.push_back({path, crop, quiet});
}

void GuiApp::after_render() {
  if (shots_.empty()) return;
  const core::Image full = window_.read_pixels();
  const float scale_x = float(full.width) / std::max(ImGui::GetIO().DisplaySize.x, 1.f);
  const float scale_y = float(full.height) / std::max(ImGui::GetIO().DisplaySize.y, 1.f);
  for (const Shot& shot : shots_) {
    try {
      const fs::path parent = fs::path(shot.path).parent_path();
      if (!parent.empty()) fs::create_directories(parent);
      if (shot.crop) {
        const int x0 = std::clamp(int(shot.crop->x * scale_x), 0, full.width - 1);
        const int y0 = std::clamp(int(shot.crop->y * scale_y), 0, full.height - 1);
        const int x1 = std::clamp(int(shot.crop->z * scale_x), x0 + 1, full.width);
        const int y1 = std::clamp(int(shot.crop->w * scale_y), y0 + 1, full.height);
        core::Image part(x1 - x0, y1 - y0, 4);
        for (int y = y0; y < y1; ++y) std::copy_n(full.at(x0, y), std::size_t(x1 - x0) * 4, part.at(0, y - y0));
        edge::write_png(part, shot.path);
      } else {
        edge::write_png(full, shot.path);
        // Beside a full screenshot: the widgets, readouts and loop figures.
        json::Value doc = probe_.to_json();
        doc["summary"] = summary();
        doc["width"] = full.width;
        doc["height"] = full.height;
        fs::path json_path = shot.path;
        json_path.replace_extension(".json");
        core::write_file_atomically(json_path.string(), doc.dump_pretty() + "\n");
      }
      if (!shot.quiet) toast("wrote " + shot.path);
    } catch (const std::exception& e) {
      toast(std::string("screenshot failed: ") + e.what(), true);
    }
  }
  shots_.clear();
}

void GuiApp::handle_plot_exports(Plot& plot) {
  if (auto path = plot.take_csv_request()) {
    std::error_code ec;
    fs::create_directories(fs::path(*path).parent_path(), ec);
    try {
      core::write_file_atomically(*path, plot.csv());
      toast("wrote " + *path);
    } catch (const FileError& e) {
      toast(e.what(), true);
    }
  }
  if (auto path = plot.take_png_request()) request_screenshot(*path, plot.rect());
}

json::Value GuiApp::summary() const {
  json::Value s;
  s["mode"] = mode_name(mode_);
  s["frames"] = static_cast<unsigned long long>(frames_);
  s["fps"] = fps_;
  s["run_s"] = started_s_ >= 0 ? now_s_ - started_s_ : 0.0;
  s["views_renders"] = static_cast<unsigned long long>(views_->renders());
  s["views_render_ms"] = views_->last_render_ms();
  s["gl_renderer"] = window_.gl_renderer();
  s["contact_events"] = static_cast<unsigned long long>(history_.contact_times.size());
  if (have_snap_) {
    json::Value loop;
    loop["rate_hz"] = snap_.loop.rate_hz;
    loop["measured_rate_hz"] = loop_rate_measured_hz_;
    loop["ticks"] = static_cast<unsigned long long>(snap_.loop.ticks);
    loop["loop_time_s"] = snap_.t_s;
    loop["deadline_misses"] = static_cast<unsigned long long>(snap_.loop.deadline_misses);
    loop["skipped_periods"] = static_cast<unsigned long long>(snap_.loop.skipped_periods);
    loop["watchdog_trips"] = static_cast<unsigned long long>(snap_.loop.watchdog_trips);
    loop["p99_period_error_s"] = haptics::LoopStats::histogram_quantile(snap_.loop.period_error_histogram, 0.99);
    loop["max_abs_period_error_s"] = snap_.loop.max_abs_period_error_s;
    loop["max_compute_s"] = snap_.loop.max_compute_s;
    loop["mean_compute_s"] = snap_.loop.mean_compute_s();
    if (live_) {
      loop["scheduling"] = live_->session().scheduling();
      loop["rows_received"] = static_cast<unsigned long long>(live_->rows_received());
      loop["max_link_gap_s"] = live_->max_link_gap_s();
    }
    s["loop"] = loop;
    s["latched_faults"] = fault_list(snap_.latched_faults);
  }
  return s;
}

// [SECTION] Script actions -----------------------------------------------------------

ScriptHooks GuiApp::script_hooks() {
  ScriptHooks h;
  h.find_widget = [this](const std::string& name) { return probe_.find(name); };
  h.action = [this](const std::string& name, const std::vector<std::string>& args) {
    in_script_action_ = true;
    const std::string why = script_action(name, args);
    in_script_action_ = false;
    return why;
  };
  h.screenshot = [this](const std::string& path) { request_screenshot(path, std::nullopt, true); };
  h.quit = [this] { quit_ = true; };
  h.condition = [this](const std::string& name) { return readout_true(name); };
  return h;
}

bool GuiApp::readout_true(const std::string& name) const {
  const json::Value doc = probe_.to_json();
  const json::Value* v = doc.find("values")->find(name);
  if (!v) return false;
  if (v->is_bool()) return v->as_bool();
  if (v->is_number()) return v->as_number() != 0;
  if (v->is_string()) return !v->as_string().empty();
  return false;
}

std::string GuiApp::script_action(const std::string& name, const std::vector<std::string>& args) {
  auto number = [&](std::size_t i, double fallback) {
    if (i >= args.size()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(args[i].c_str(), &end);
    return end && *end == 0 ? v : fallback;
  };
  if (name == "mode") {
    auto m = args.empty() ? std::nullopt : parse_mode(args[0]);
    if (!m) return "mode needs tele-touch, tactile, viewer or push";
    set_mode(*m);
  } else if (name == "scenario") {
    if (args.empty()) return "scenario needs a name";
    const auto& all = training_scenarios();
    if (std::find(all.begin(), all.end(), args[0]) == all.end()) return "unknown scenario " + args[0];
    load_scenario(args[0]);
    set_mode(mode_);
  } else if (name == "finger") {
    master_.set_held_force(number(0, 0));
    held_force_N_ = master_.held_force_N();
  } else if (name == "release") {
    master_.release();
  } else if (name == "reset-faults") {
    if (live_) live_->post({haptics::LoopCommand::Kind::ResetFaults});
  } else if (name == "record") {
    if (!args.empty() && args[0] == "stop") stop_recording();
    else start_recording(args.empty() ? out_path("session", "tnrec") : args[0]);
  } else if (name == "replay") {
    if (args.empty()) return "replay needs a file";
    replay_speed_ = number(1, 1);
    return open_replay(args[0]);
  } else if (name == "live") {
    close_replay();
  } else if (name == "open") {
    if (args.empty()) return "open needs a file";
    const std::string why = open_file(args[0]);
    if (!why.empty()) return why;
    set_mode(Mode::viewer);
  } else if (name == "path") {
    // Fractions of the map: x0 y0 x1 y1 [x2 y2 ...].
    if (args.size() < 4 || args.size() % 2) return "path needs pairs of map fractions (x0 y0 x1 y1 ...)";
    const core::HeightMap& m = views_->map_info();
    path_m_.clear();
    for (std::size_t i = 0; i + 1 < args.size(); i += 2)
      path_m_.emplace_back(m.xoff_m + number(i, 0) * m.xreal_m, m.yoff_m + number(i + 1, 0) * m.yreal_m);
  } else if (name == "follow") {
    if (path_m_.size() < 2 || !live_) return "no path to follow (draw one, or `do path ...`)";
    if (args.size() > 0) path_speed_m_per_s_ = number(0, path_speed_m_per_s_);
    path_history_.clear(path_m_.front());
    live_->follow_path(path_m_, path_speed_m_per_s_);
  } else if (name == "profile") {
    if (args.size() != 4) return "profile needs x0 y0 x1 y1 as map fractions";
    const core::HeightMap& m = views_->map_info();
    profile_m_ = std::array<Eigen::Vector2d, 2>{
        Eigen::Vector2d(m.xoff_m + number(0, 0) * m.xreal_m, m.yoff_m + number(1, 0) * m.yreal_m),
        Eigen::Vector2d(m.xoff_m + number(2, 1) * m.xreal_m, m.yoff_m + number(3, 1) * m.yreal_m)};
  } else if (name == "camera") {
    views_->view3d.camera.azimuth_deg = number(0, views_->view3d.camera.azimuth_deg);
    views_->view3d.camera.elevation_deg = number(1, views_->view3d.camera.elevation_deg);
    views_->view3d.camera.zoom = number(2, views_->view3d.camera.zoom);
  } else if (name == "controller") {
    if (args.empty() || (args[0] != "vi" && args[0] != "frs")) return "controller needs vi or frs";
    choices_.controller = args[0] == "vi" ? haptics::ControllerKind::VirtualImpedance : haptics::ControllerKind::ForceReflectingServo;
    start_session();
  } else if (name == "set") {
    for (const auto& kv : args) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) return "set needs key=value";
      const std::string why = params_.set_value(kv.substr(0, eq), kv.substr(eq + 1));
      if (!why.empty()) return why;
    }
    start_session();
  } else if (name == "push") {
    return push_action(args);
  } else if (name == "params") {
    show_params_ = args.empty() || args[0] != "hide";
  } else if (name == "param") {
    // As if typed into the editor: a refusal shows on its row (not a script error).
    if (args.size() != 2) return "param needs KEY VALUE";
    show_params_ = true;
    params_.edit(args[0], args[1]);
  } else {
    return "unknown action '" + name + "' (mode, scenario, finger, release, reset-faults, record, replay, live, open, "
                                       "path, follow, profile, camera, controller, set, push, params, param)";
  }
  return "";
}

}  // namespace telenano::app::gui
