// [SECTION] The frame: layout, top bar, fault banner, status bar, toasts,
// screenshots and the script's hooks. The modes live in app/gui/mode_*.cpp,
// the teleoperation session they share in app/gui/session_host.cpp.
#include "app/gui/app.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "app/edge/png_file.hpp"
#include "app/gui/mode_calibrate.hpp"
#include "app/gui/mode_push.hpp"
#include "app/gui/mode_push3d.hpp"
#include "app/gui/mode_replay.hpp"
#include "app/gui/mode_tactile.hpp"
#include "app/gui/mode_touch.hpp"
#include "app/gui/mode_train.hpp"
#include "app/gui/mode_viewer.hpp"
#include "app/gui/script_actions.hpp"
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

// The status bar's slave field: "slave comedi 1000 Hz  p50 40 µs  p99 41 µs".
std::string slave_line(const haptics::SlaveStatus& s) {
  std::string out = "slave " + s.kind + " " + core::format_si(s.io_rate_hz, "Hz", 3) + "  p50 " +
                    core::format_si(s.latency_p50_s, "s", 2) + "  p99 " + core::format_si(s.latency_p99_s, "s", 2);
  if (s.faults) out += s.retreated ? "  FAULT (retreated)" : "  FAULT (retreating)";
  return out;
}

// A panel's name in its top-left corner.
void panel_label(ImDrawList* dl, const ImVec4& r, const char* text) {
  const ImVec2 ts = ImGui::CalcTextSize(text);
  dl->AddRectFilled({r.x + 6, r.y + 6}, {r.x + 14 + ts.x, r.y + 10 + ts.y}, IM_COL32(0, 0, 0, 120), 3);
  dl->AddText({r.x + 10, r.y + 8}, IM_COL32(220, 225, 230, 255), text);
}
}  // namespace

// [SECTION] The app and its modes ---------------------------------------------------

GuiApp::GuiApp(GuiWindow& window, const GuiOptions& options)
    : window_(window), options_(options), views_(std::make_unique<ViewPanel>()), session_(*this, options.session) {
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  // The modes, in kModeTable's order (app/gui/mode.cpp).
  ModeHost& host = *this;
  auto touch = std::make_unique<TouchMode>(host, session_);
  auto tactile = std::make_unique<TactileMode>(host, session_);
  auto viewer = std::make_unique<ViewerMode>(host);
  auto push3d = std::make_unique<Push3dMode>(host, session_);
  auto replay = std::make_unique<ReplayMode>(host, session_, *touch, *tactile, *push3d);
  viewer_ = viewer.get();
  replay_ = replay.get();
  replay_->set_speed(options_.replay_speed);
  modes_.push_back(std::move(touch));
  modes_.push_back(std::move(tactile));
  modes_.push_back(std::move(viewer));
  modes_.push_back(std::make_unique<PushMode>(host, session_));
  modes_.push_back(std::make_unique<TrainMode>(host, session_));
  modes_.push_back(std::move(push3d));
  modes_.push_back(std::make_unique<CalibrateMode>(host, session_));
  modes_.push_back(std::move(replay));

  const ModeKind first = options_.file.empty() ? options_.mode : ModeKind::viewer;
  const std::string scenario =
      !options_.scenario.empty() ? options_.scenario : (first == ModeKind::tactile ? "tactile-grating" : "touch-si");
  session_.load_scenario(scenario);
  if (!options_.file.empty())
    if (const std::string why = viewer_->open_file(options_.file); !why.empty()) toast(why, true);
  switch_mode(first);
  if (!options_.record.empty()) {
    if (auto why = active_->start_recording(options_.record)) {  // a mode with its own session (the 3-DOF push)
      if (!why->empty()) throw InputError("--record " + options_.record + ": " + *why);
    } else {
      session_.record_from_start(options_.record, active_->shown_as());
    }
  }
  if (!options_.replay.empty())
    if (const std::string why = open_replay(options_.replay); !why.empty()) throw InputError(why);
}

// The modes go first (the workbench aborts and joins its threads), then the session.
GuiApp::~GuiApp() = default;

GuiMode& GuiApp::mode(ModeKind kind) {
  for (const auto& m : modes_)
    if (m->kind() == kind) return *m;
  return *modes_.front();
}

void GuiApp::switch_mode(ModeKind kind) {
  if (active_) active_->leave();
  active_ = &mode(kind);
  active_->enter();
}

// The active mode's own session when it has one, else the shared one.
void GuiApp::start_recording(const std::string& path) {
  if (auto why = active_->start_recording(path)) {
    if (why->empty()) toast("recording to " + path);
    else toast(*why, true);
    return;
  }
  session_.start_recording(path, active_->shown_as());
}

void GuiApp::stop_recording() {
  if (active_->recording()) active_->stop_recording();
  else session_.stop_recording();
}

std::string GuiApp::open_replay(const std::string& path) {
  const std::string why = replay_->open(path);
  if (why.empty() && active_ != replay_) switch_mode(ModeKind::replay);
  return why;
}

const Fonts& GuiApp::fonts() const { return window_.fonts(); }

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
  toasts_.push_back({text, error, clock_.now_s + (error ? 8.0 : 4.0)});
}

void GuiApp::browse(FileBrowser::Mode mode, const std::string& title, const fs::path& start,
                    std::vector<std::string> extensions, const std::string& file_name,
                    std::function<std::string(const fs::path&)> chosen) {
  browser_.open(mode, title, start, std::move(extensions), file_name);
  browser_chosen_ = std::move(chosen);
}

// [SECTION] Frame ------------------------------------------------------------------

void GuiApp::tick_clock(double now_s) {
  clock_.now_s = now_s;
  if (started_s_ < 0) started_s_ = now_s;
  ++frames_;
  frame_times_.push_back(now_s);
  while (frame_times_.size() > 2 && frame_times_.back() - frame_times_.front() > 2.0) frame_times_.pop_front();
  if (frame_times_.size() >= 2)
    clock_.fps = double(frame_times_.size() - 1) / std::max(frame_times_.back() - frame_times_.front(), 1e-9);
  clock_.frame_ms = last_frame_s_ > 0 ? 1e3 * (now_s - last_frame_s_) : 0;
  last_frame_s_ = now_s;
}

void GuiApp::frame(double now_s) {
  tick_clock(now_s);
  probe_.begin_frame();
  // News from the threads: the loop's (its finger pushes in the modes that show the master), the mode's.
  const ModeKind shown = active_->shown_as();
  session_.pull(active_ != replay_ && (shown == ModeKind::touch || shown == ModeKind::tactile));
  active_->pull();
  session_.update_loop_rate(now_s);

  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float W = vp->Size.x, H = vp->Size.y - kStatusHeight;
  top_bar(kTopBarHeight);
  status_bar(H, kStatusHeight);
  float y = kTopBarHeight;
  const haptics::TeleopSnapshot* snap = session_.snapshot();
  const std::optional<haptics::SlaveStatus> slave = session_.slave_status();
  if ((snap && snap->latched_faults) || !session_.error().empty() || (slave && slave->faults)) {
    fault_banner(y, kBannerHeight);
    y += kBannerHeight;
  }
  const float views_h = std::floor((H - y) * active_->layout().views_share);

  // Left: the mode's controls.
  place(0, y, kLeftWidth, H - y);
  ImGui::Begin("##controls", nullptr, kPanelFlags & ~ImGuiWindowFlags_NoScrollbar);
  active_->controls();
  ImGui::End();

  // The views, laid out as `telenano snapshot --view composite` lays them.
  views_panel(kLeftWidth, y, W - kLeftWidth, views_h);

  // Below the views: the plots.
  place(kLeftWidth, y + views_h, W - kLeftWidth, H - y - views_h);
  ImGui::Begin("##plots", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollWithMouse);
  active_->plots(ImGui::GetContentRegionAvail());
  ImGui::End();

  floating_windows();
  draw_toasts();
  readouts();
}

void GuiApp::views_panel(float x, float y, float w, float h) {
  place(x, y, w, h);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {0, 0});
  ImGui::Begin("##views", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollWithMouse);
  const core::Scene scene = active_->scene();
  const ViewInput2D input = views_->draw(ImGui::GetContentRegionAvail(), scene);
  active_->views_input(input);
  // Panel names, and the mode's marks over the views.
  const ModeLayout layout = active_->layout();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  panel_label(dl, views_->rect_3d(), "3-D  Nano Visulator");
  panel_label(dl, views_->rect_2d(), layout.caption_2d.c_str());
  active_->overlay(dl);
  panel_label(dl, views_->rect_om(), layout.caption_om.c_str());
  probe_.rect("view3d", views_->rect_3d());
  probe_.rect("view2d", views_->rect_2d());
  probe_.rect("om", views_->rect_om());
  probe_.rect("om_image", views_->om_image_rect());
  if (auto t = views_->tip_pixel_3d()) probe_.value("tip_pixel_3d", json::Array{double(t->x), double(t->y)});
  if (auto t = views_->tip_pixel_2d()) probe_.value("tip_pixel_2d", json::Array{double(t->x), double(t->y)});
  if (scene.tip) probe_.value("tip_m", json::Array{scene.tip->apex_m.x(), scene.tip->apex_m.y(), scene.tip->apex_m.z()});
  if (const auto& p = input.hover_3d) {
    probe_.value("pick_3d_m", json::Array{p->position_m.x(), p->position_m.y(), p->position_m.z()});
    probe_.value("pick_3d_sample", json::Array{p->sample.x(), p->sample.y()});
    probe_.value("pick_3d_on_wall", p->on_wall);
  }
  if (views_->has_map()) probe_.value("map_pitch_m", json::Array{views_->map_info().dx_m(), views_->map_info().dy_m()});
  probe_.value("camera_azimuth_deg", views_->view3d().camera.azimuth_deg);
  probe_.value("camera_elevation_deg", views_->view3d().camera.elevation_deg);
  ImGui::End();
  ImGui::PopStyleVar();
}

// Floating: the parameter editor and the file browser.
void GuiApp::floating_windows() {
  if (show_params_) {
    ImGui::SetNextWindowSize({560, 620}, ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowPos({kLeftWidth + 40, kTopBarHeight + 40}, ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Parameters", &show_params_)) {
      if (session_.params().draw(browser_)) {
        session_.start();
        toast("session restarted with the edited parameters");
      }
    }
    ImGui::End();
  }
  if (browser_chosen_ && browser_.is_open()) {
    if (auto path = browser_.draw()) {
      const auto chosen = std::move(browser_chosen_);
      browser_chosen_ = nullptr;
      if (const std::string why = chosen(*path); !why.empty()) toast(why, true);
    }
    if (!browser_.is_open()) browser_chosen_ = nullptr;
  }
}

// Readouts for the probe.
void GuiApp::readouts() {
  const SignalHistory& history = session_.history();
  probe_.value("mode", mode_name(active_->shown_as()));
  probe_.value("fps", clock_.fps);
  probe_.value("frames", static_cast<unsigned long long>(frames_));
  probe_.value("views_render_ms", views_->last_render_ms());
  probe_.value("replaying", active_ == replay_);
  probe_.value("contact_events", static_cast<unsigned long long>(history.contact_times_s.size()));
  probe_.value("finger_N", session_.master_widget().finger_force_N());
  if (const haptics::TeleopSnapshot* snap = session_.snapshot()) {
    probe_.value("loop_rate_hz", snap->loop.rate_hz);
    probe_.value("loop_measured_rate_hz", session_.measured_rate_hz());
    probe_.value("loop_ticks", static_cast<unsigned long long>(snap->loop.ticks));
    probe_.value("deadline_misses", static_cast<unsigned long long>(snap->loop.deadline_misses));
    probe_.value("latched_faults", fault_list(snap->latched_faults));
    probe_.value("contact", snap->contact);
    probe_.value("F_m_N", snap->master_F_N);
    probe_.value("F_s_N", snap->slave_F_N);
    probe_.value("gap_m", snap->gap_m);
  }
  if (active_->recording()) probe_.value("recording", true);
  else if (session_.live()) probe_.value("recording", session_.recording());
  probe_.value("session_running", session_.live() != nullptr);
  probe_.value("session_opening", session_.opening());
  probe_.value("session_opening_text", session_.opening_text());
  probe_.value("frames_while_opening", static_cast<unsigned long long>(session_.frames_while_opening()));
  if (session_.observing()) {
    probe_.value("observing", session_.observed());
    probe_.value("observer_frames", static_cast<unsigned long long>(session_.observer_frames()));
    probe_.value("observer_master_connected", session_.observed_master_connected());
    probe_.value("observer_answer", session_.observer_answer());
    probe_.value("refused_commands", static_cast<unsigned long long>(session_.refused_commands()));
  }
  probe_.value("slave", session_.disconnected() ? "" : session_.slave_text());
  probe_.value("session_error", session_.error());
  if (const auto slave = session_.slave_status()) {
    probe_.value("slave_kind", slave->kind);
    probe_.value("slave_io_rate_hz", slave->io_rate_hz);
    probe_.value("slave_latency_ms_p50", slave->latency_p50_s * 1e3);
    probe_.value("slave_latency_ms_p99", slave->latency_p99_s * 1e3);
    probe_.value("slave_faults", static_cast<unsigned long long>(slave->faults));
  }
  active_->readouts(probe_);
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
  for (ModeKind m : selectable_modes()) {
    const bool active = active_->shown_as() == m;
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_TabActive));
    if (ImGui::Button(mode_button(m))) switch_mode(m);
    if (active) ImGui::PopStyleColor();
    probe_.item(std::string("mode_") + mode_name(m));
    ImGui::SameLine();
  }
  ImGui::SameLine(0, 24);
  // Record, replay, screenshot.
  const bool replaying = active_ == replay_;
  const auto own = active_->recording();  // a mode recording its own session
  const bool recording = own || session_.recording();
  if (recording) ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(160, 40, 36, 255));
  std::string rec_label = recording ? "Stop recording" : "Record";
  if (recording) {
    const haptics::TeleopSnapshot* snap = session_.snapshot();
    char buf[64];
    std::snprintf(buf, sizeof buf, "Stop recording (%.1f s)",
                  own ? own->second
                      : double(session_.live()->recorded_samples()) / std::max(1.0, snap ? snap->loop.rate_hz : 0.0));
    rec_label = buf;
  }
  if (replaying) ImGui::BeginDisabled();
  if (ImGui::Button((rec_label + "###record").c_str())) {
    if (recording) stop_recording();
    else start_recording(out_path("session", "tnrec"));
  }
  if (replaying) ImGui::EndDisabled();
  if (recording) ImGui::PopStyleColor();
  probe_.item("record");
  ImGui::SameLine();
  if (ImGui::Button("Replay..."))
    browse(FileBrowser::Mode::open, "Replay a recording", options_.out_dir, {".tnrec"}, "",
           [this](const fs::path& p) { return open_replay(p.string()); });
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

// [SECTION] Status bar and fault banner -------------------------------------------------

void GuiApp::status_bar(float y, float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  place(0, y, vp->Size.x, height);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(20, 23, 27, 255));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {10, 3});
  ImGui::Begin("##status", nullptr, kPanelFlags);
  // Graphics rate, loop rate, jitter, misses, faults; the scheduling on the right.
  char fps[48], loop[192], jitter[48], misses[48];
  std::snprintf(fps, sizeof fps, "GUI %.1f fps", clock_.fps);
  const std::optional<ModeStatus> own = active_->status();
  const haptics::TeleopSnapshot* snap = session_.snapshot();
  if (session_.observing() && !own) {
    // The remote session: its loop as the frames count its ticks, the frames received.
    std::snprintf(loop, sizeof loop, "observing %s", session_.observed().c_str());
    std::snprintf(jitter, sizeof jitter, "remote loop %.0f Hz", session_.measured_rate_hz());
    std::snprintf(misses, sizeof misses, "frames %llu", static_cast<unsigned long long>(session_.observer_frames()));
  } else if (session_.opening() && !own) {
    // A rig's approach on its worker: the window goes on, the bar says how far it is.
    std::snprintf(loop, sizeof loop, "%s", session_.opening_text().c_str());
    jitter[0] = misses[0] = 0;
  } else if (own) {
    std::snprintf(loop, sizeof loop, "%s", own->loop.c_str());
    std::snprintf(jitter, sizeof jitter, "%s", own->clock.c_str());
    misses[0] = 0;
  } else if (snap) {
    std::snprintf(loop, sizeof loop, "loop %.0f Hz (%.0f measured)", snap->loop.rate_hz, session_.measured_rate_hz());
    const double p99 = haptics::LoopStats::histogram_quantile(snap->loop.period_error_histogram, 0.99);
    std::snprintf(jitter, sizeof jitter, "jitter p99 ≤ %s", core::format_si(p99, "s", 2).c_str());
    std::snprintf(misses, sizeof misses, "misses %llu", static_cast<unsigned long long>(snap->loop.deadline_misses));
  } else {
    std::snprintf(loop, sizeof loop, "loop: not running");
    jitter[0] = misses[0] = 0;
  }
  const std::uint32_t faults = snap && !own ? (snap->latched_faults | snap->faults) : 0;
  const std::string fault_text = faults ? "faults: " + fault_list(faults) : "faults: none";
  ImGui::PushFont(window_.fonts().mono);
  const float spacing = 26;
  ImGui::AlignTextToFramePadding();
  const std::pair<const char*, const char*> fields[] = {{fps, "fps"}, {loop, "loop_rate"}, {jitter, "jitter"}, {misses, "misses"}};
  for (std::size_t i = 0; i < std::size(fields); ++i) {
    if (i > 0) ImGui::SameLine(0, spacing);
    ImGui::TextUnformatted(fields[i].first);
    probe_.item(fields[i].second);
  }
  ImGui::SameLine(0, spacing);
  ImGui::TextColored(faults ? ImVec4(1.f, 0.45f, 0.35f, 1.f) : ImVec4(0.45f, 0.8f, 0.5f, 1.f), "%s", fault_text.c_str());
  probe_.item("faults");
  // The slave: its kind, I/O rate and latency (median, p99; teleop's JSON "slave").
  if (session_.live() && !own && !session_.observing()) {
    ImGui::SameLine(0, spacing);
    const std::optional<haptics::SlaveStatus> slave = session_.slave_status();
    const std::string text = slave ? slave_line(*slave) : "slave sim (in process)";
    if (slave && slave->faults) ImGui::TextColored(ImVec4(1.f, 0.45f, 0.35f, 1.f), "%s", text.c_str());
    else ImGui::TextUnformatted(text.c_str());
    probe_.item("slave_status");
  }
  // Right: what runs the loop, and the recording.
  std::string right;
  const haptics::LiveSession* live = session_.live();
  if (live && active_ != replay_) right = live->session().scheduling();
  if (live && live->recording()) right = "● REC " + live->recording_path() + "   " + right;
  if (const auto own = active_->recording()) right = "● REC " + own->first;
  if (!right.empty()) {
    const float w = ImGui::CalcTextSize(right.c_str()).x;
    ImGui::SameLine(0, spacing);
    ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - w));
    ImGui::TextDisabled("%s", right.c_str());
  }
  ImGui::PopFont();
  ImGui::End();
  ImGui::PopStyleVar();
  ImGui::PopStyleColor();
}

void GuiApp::fault_banner(float y, float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  place(0, y, vp->Size.x, height);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, colors::fault_banner);
  ImGui::Begin("##banner", nullptr, kPanelFlags);
  ImGui::AlignTextToFramePadding();
  if (!session_.error().empty()) {
    ImGui::TextUnformatted(("The session could not start: " + session_.error()).c_str());
  } else {
    const std::uint32_t latched = session_.snapshot() ? session_.snapshot()->latched_faults : 0;
    std::string what = "FAULT latched: " + fault_list(latched);
    if (latched & haptics::kFaultsZeroingForce) what += " — the master force is zeroed and the stage holds";
    // A rig's own fault: what it saw, and its retreat (docs/rig.md "Safety").
    if (const auto slave = session_.slave_status(); slave && slave->faults)
      what += " — the " + slave->kind + " slave: " + slave->fault_message + (slave->retreated ? " (retreated)" : " (retreating)");
    if (latched & haptics::kFaultDeflectionSaturated) what += " — the deflection saturated: the approach stopped";
    ImGui::TextUnformatted(what.c_str());
    ImGui::SameLine();
    if (ImGui::Button("Reset faults")) session_.post({haptics::LoopCommand::Kind::ResetFaults});
    probe_.item("reset_faults");
  }
  probe_.rect("fault_banner", {0, y, vp->Size.x, y + height});
  ImGui::End();
  ImGui::PopStyleColor();
}

void GuiApp::draw_toasts() {
  toasts_.erase(std::remove_if(toasts_.begin(), toasts_.end(), [&](const Toast& t) { return t.until_s < clock_.now_s; }),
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

// [SECTION] Screenshots and exports ----------------------------------------------------------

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

void GuiApp::export_plot(Plot& plot) {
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
  s["mode"] = mode_name(active_->shown_as());
  s["frames"] = static_cast<unsigned long long>(frames_);
  s["fps"] = clock_.fps;
  s["run_s"] = started_s_ >= 0 ? clock_.now_s - started_s_ : 0.0;
  s["views_renders"] = static_cast<unsigned long long>(views_->renders());
  s["views_render_ms"] = views_->last_render_ms();
  s["gl_renderer"] = window_.gl_renderer();
  s["contact_events"] = static_cast<unsigned long long>(session_.history().contact_times_s.size());
  if (const haptics::TeleopSnapshot* snap = session_.snapshot()) {
    json::Value loop;
    loop["rate_hz"] = snap->loop.rate_hz;
    loop["measured_rate_hz"] = session_.measured_rate_hz();
    loop["ticks"] = static_cast<unsigned long long>(snap->loop.ticks);
    loop["loop_time_s"] = snap->t_s;
    loop["deadline_misses"] = static_cast<unsigned long long>(snap->loop.deadline_misses);
    loop["skipped_periods"] = static_cast<unsigned long long>(snap->loop.skipped_periods);
    loop["watchdog_trips"] = static_cast<unsigned long long>(snap->loop.watchdog_trips);
    loop["p99_period_error_s"] = haptics::LoopStats::histogram_quantile(snap->loop.period_error_histogram, 0.99);
    loop["max_abs_period_error_s"] = snap->loop.max_abs_period_error_s;
    loop["max_compute_s"] = snap->loop.max_compute_s;
    loop["mean_compute_s"] = snap->loop.mean_compute_s();
    if (const haptics::LiveSession* live = session_.live()) {
      loop["scheduling"] = live->session().scheduling();
      loop["rows_received"] = static_cast<unsigned long long>(live->rows_received());
      loop["max_link_gap_s"] = live->max_link_gap_s();
    }
    s["loop"] = loop;
    s["latched_faults"] = fault_list(snap->latched_faults);
  }
  return s;
}

// [SECTION] Script hooks and actions ----------------------------------------------------------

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

// The app's own actions (mode, record, camera, params, param), then the
// session's, then the modes' (app/gui/script_actions.hpp lists them all).
std::string GuiApp::script_action(const std::string& name, const std::vector<std::string>& args) {
  if (const std::string why = check_action(name, args); !why.empty()) return why;
  if (name == "mode") {
    switch_mode(*parse_mode(args[0]));
  } else if (name == "record") {
    if (!args.empty() && args[0] == "stop") stop_recording();
    else start_recording(args.empty() ? out_path("session", "tnrec") : args[0]);
  } else if (name == "camera") {
    render::OrbitCamera& camera = views_->edit_3d().camera;
    if (args.size() > 0) camera.azimuth_deg = action_number(args, 0);
    if (args.size() > 1) camera.elevation_deg = action_number(args, 1);
    if (args.size() > 2) camera.zoom = action_number(args, 2);
  } else if (name == "params") {
    show_params_ = args.empty() || args[0] != "hide";
  } else if (name == "param") {
    // As if typed into the editor: a refusal shows on its row (not a script error).
    show_params_ = true;
    session_.params().edit(args[0], args[1]);
  } else {
    if (auto done = session_.action(name, args)) return *done;
    for (const auto& m : modes_)
      if (auto done = m->action(name, args)) return *done;
  }
  return "";
}

}  // namespace telenano::app::gui
