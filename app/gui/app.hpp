// The telenano desktop app (issue 6): one window, the Nano Visulator's three
// views side by side (render/layout.hpp), controls on the left, live plots
// below, status and faults always on top. Training mode by default: the
// virtual master, the Nano Simulator slave and a virtual sample.
//
// Threads: the loop (haptics::TeleopSession) and the link (haptics/session/live_session)
// run the teleoperation; this class runs on the UI thread only. Each frame it
// copies the newest snapshot and the new log rows, then draws from its own
// copies (STYLE.md, MuJoCo's habit): nothing it draws is shared.
//
// Files: app.cpp (frame, top bar, banner, screenshots, script actions),
// app_session.cpp (sessions, signal history, recording, replay),
// app_touch.cpp, app_tactile.cpp, app_viewer.cpp, app_push.cpp (the four modes).
#pragma once

#include <Eigen/Core>
#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/file_browser.hpp"
#include "app/gui/master_widget.hpp"
#include "app/gui/param_editor.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/probe.hpp"
#include "app/gui/script.hpp"
#include "app/gui/training.hpp"
#include "app/gui/views.hpp"
#include "app/tasks/push_workbench.hpp"
#include "app/vision/frame_source.hpp"
#include "app/vision/om_camera.hpp"
#include "haptics/session/live_session.hpp"
#include "haptics/session/recording.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::app::gui {

class GuiWindow;

enum class Mode { touch, tactile, viewer, push };
const char* mode_name(Mode mode);  // "tele-touch" | "tactile" | "viewer" | "push"
std::optional<Mode> parse_mode(const std::string& name);

struct GuiOptions {
  std::string file;             // open in the file viewer
  std::string mode = "tele-touch";
  std::string scenario;         // "" = the mode's default
  std::string record;           // record the session from the start to this file
  std::string replay;           // open this recording
  double replay_speed = 1;
  std::string out_dir = "out";  // screenshots, recordings, exports
  bool realtime_priority = true;
  int watchdog_periods = 5;     // the loop's watchdog (haptics/loop/fixed_rate_loop.hpp)
};

// The loop's log rows as columns (SI), for plots and views.
struct SignalHistory {
  std::vector<double> t, x_m, x_s_over_alpha_p, F_m, alpha_f_F_s, F_s, gap, tip_x, tip_y, surface, stage_z,
      alpha_p_x_m;
  std::vector<unsigned char> contact;
  std::vector<double> contact_times;  // starts of contact (the plots' markers)
  double alpha_p = 1;                 // to express x_s in master units
  void clear();
  void append(const haptics::TeleopRecord& r);
  // Keep at most `keep` rows (drops the oldest in blocks).
  void trim(std::size_t keep);
  std::size_t size() const { return t.size(); }
};

// Rows along a followed tactile path, against the distance travelled.
struct PathHistory {
  std::vector<double> s, surface, alpha_p_x_m, stage_z, alpha_f_F_s, F_m;
  bool started = false;
  double last_x = 0, last_y = 0;
  // Rows count from the first one at the path's start (the tip jumps there).
  std::optional<Eigen::Vector2d> start_m;
  void clear(std::optional<Eigen::Vector2d> start = std::nullopt) {
    *this = PathHistory{};
    start_m = start;
  }
  void append(const haptics::TeleopRecord& r);
};

class GuiApp {
 public:
  GuiApp(GuiWindow& window, const GuiOptions& options);
  ~GuiApp();

  // Build this frame's UI (between ImGui::NewFrame and the render).
  void frame(double now_s);
  // After the UI is drawn into the back buffer: pending screenshots.
  void after_render();
  bool quit_requested() const { return quit_; }
  ScriptHooks script_hooks();
  const std::string& status_line() const { return status_; }
  // The numbers a test or report wants at the end: fps, loop rate, misses.
  json::Value summary() const;

 private:
  // app.cpp
  void top_bar(float height);
  void status_bar(float y, float height);
  void fault_banner(float y, float height);
  void status_readouts();
  void request_screenshot(const std::string& path, std::optional<ImVec4> crop = std::nullopt, bool quiet = false);
  std::string script_action(const std::string& name, const std::vector<std::string>& args);
  void toast(const std::string& text, bool error = false);
  bool readout_true(const std::string& name) const;
  void draw_toasts();
  std::string out_path(const std::string& stem, const std::string& extension) const;
  void handle_plot_exports(Plot& plot);

  // app_session.cpp
  void start_session();
  void stop_session();
  void pull_signals();
  void set_mode(Mode mode);
  void load_scenario(const std::string& scenario, bool start = true);
  void show_training_views();
  core::Scene live_scene() const;
  void start_recording(const std::string& path);
  void stop_recording();
  std::string open_replay(const std::string& path);
  void close_replay();
  void advance_replay(double now_s);
  void replay_controls();
  json::Value recording_meta() const;
  void update_loop_rates(double now_s);

  // app_touch.cpp
  void touch_controls();
  void session_controls();
  void touch_plots(ImVec2 size);
  void fill_time_plots();
  // app_tactile.cpp
  void tactile_controls();
  void tactile_plots(ImVec2 size);
  void tactile_views_input(const ViewInput2D& input);
  // app_viewer.cpp
  void viewer_controls();
  void viewer_plots(ImVec2 size);
  void viewer_views_input(const ViewInput2D& input);
  std::string open_file(const std::string& path);
  void show_viewer_channel();
  // app_push.cpp
  void push_enter();
  void push_leave();
  void push_restart();
  void push_pull();
  void push_controls();
  void push_calibration_table();
  void push_plots(ImVec2 size);
  void push_views_input(const ViewInput2D& input);
  void push_overlay(ImDrawList* dl);
  core::Scene push_scene() const;
  void push_replan();
  void push_click(const Eigen::Vector2d& px);
  std::string push_open_source(const std::string& spec);
  std::string push_action(const std::vector<std::string>& args);
  std::string push_status() const;
  void push_readouts();

  GuiWindow& window_;
  GuiOptions options_;
  Mode mode_ = Mode::touch;
  bool quit_ = false;
  UiProbe probe_;

  // Training session.
  TrainingChoices choices_;
  ParamEditor params_;
  std::unique_ptr<TrainingSetup> setup_;
  std::unique_ptr<haptics::LiveSession> live_;
  std::string session_error_;
  haptics::TeleopSnapshot snap_{};
  bool have_snap_ = false;
  std::uint64_t next_row_ = 0;
  SignalHistory history_;
  PathHistory path_history_;
  core::Image training_om_;
  double surface_z_min_ = 0, surface_z_max_ = 0;  // the sample's height range (tip display clamp)
  bool training_views_shown_ = false;

  // Replay.
  std::unique_ptr<haptics::Recording> replay_;
  std::string replay_path_;
  double replay_speed_ = 1, replay_t_ = 0, replay_wall_ = 0;
  std::size_t replay_index_ = 0;
  bool replay_paused_ = false;

  // Views and widgets.
  std::unique_ptr<ViewPanel> views_;
  MasterWidget master_;
  FileBrowser browser_;
  enum class BrowserUse { none, open_file, replay, save_export } browser_use_ = BrowserUse::none;
  bool show_params_ = false;
  Plot plot_positions_, plot_forces_, plot_curve_;
  Plot plot_path_height_, plot_path_force_;
  Plot plot_profile_;

  // Tactile path (sample metres) and speed.
  std::vector<Eigen::Vector2d> path_m_;
  bool drawing_path_ = false;
  double path_speed_m_per_s_ = 0;
  double held_force_N_ = 0.2;

  // File viewer.
  core::AfmFile file_;
  std::string file_error_;
  int channel_ = 0, level_ = 0;
  core::HeightMap viewer_map_;
  std::optional<std::array<Eigen::Vector2d, 2>> profile_m_;

  // Pushing mode (task-based, Sec. 7.5.2).
  std::unique_ptr<tasks::PushWorkbench> push_;
  tasks::PushLive push_live_;
  std::uint64_t push_frame_serial_ = 0;
  core::Image push_frame_;             // what the OM panel shows
  std::vector<tasks::PushPick> push_picks_;
  std::optional<tasks::PushPlanView> push_plan_;
  std::string push_plan_why_, push_message_;
  bool push_message_error_ = false;
  // The plan in frozen-image pixels (drawn while the worker owns the session).
  struct PlanLegPx {
    Eigen::Vector2d from, to, landing;
    int order = 0, leg = 0, legs = 1;
    double approach_deg = 0, length_m = 0;
  };
  std::vector<PlanLegPx> push_plan_px_;
  vision::DetectMethod push_method_ = vision::DetectMethod::components;
  bool push_line_targets_ = false;
  std::optional<std::array<Eigen::Vector2d, 2>> push_line_px_;
  double push_speed_ = 5;
  std::size_t push_legs_seen_ = 0;
  bool push_ran_ = false, push_was_busy_ = false;
  std::optional<vision::Detection> push_last_detection_;
  std::optional<Eigen::Vector2d> push_last_click_px_;
  Eigen::Vector2d push_tip_px_{0, 0};    // the calibrated tip pixel (read while idle)
  core::HeightMap push_map_;          // the substrate the 3-D and 2-D views show
  std::string push_source_ = "synthetic";  // "synthetic" | "camera:N" | "file:PATH"
  std::unique_ptr<vision::FrameSource> push_camera_;
  double push_camera_next_s_ = 0;
  int push_camera_index_ = 0;
  char push_video_path_[512] = {};
  int push_pending_ = -1;                // the pick waiting for its target click
  std::vector<Eigen::Vector2d> push_pick_m_;  // the picks in the sample frame (the 3-D and 2-D views)
  // Every particle detected on the frozen image (after each job), and those
  // of them not picked: frozen-image pixels (the planner's obstacles) and
  // the sample frame (drawn neutral in the 3-D and 2-D views).
  std::vector<Eigen::Vector2d> push_seen_px_, push_other_px_, push_other_m_;
  double push_fps_sum_ = 0;
  std::uint64_t push_fps_frames_ = 0, push_om_frames_ = 0;
  double push_om_seconds_ = 0;  // UI time while pushing (the OM panel's frame rate)
  int push_overlay_items_ = 0;
  Plot plot_push_;

  // Rates and readouts.
  double fps_ = 0, frame_ms_ = 0, last_frame_s_ = 0;
  std::deque<double> frame_times_;
  double loop_rate_measured_hz_ = 0;
  std::deque<std::pair<double, std::uint64_t>> tick_samples_;  // (wall s, ticks)
  std::uint64_t frames_ = 0;
  double started_s_ = -1;
  std::string status_;

  // Screenshots and messages.
  struct Shot {
    std::string path;
    std::optional<ImVec4> crop;
    bool quiet = false;  // scripted: no toast (it would show in the next picture)
  };
  std::vector<Shot> shots_;
  struct Toast {
    std::string text;
    bool error;
    double until_s;
  };
  std::vector<Toast> toasts_;
  double now_s_ = 0;
  bool in_script_action_ = false;  // script actions show only error toasts
};

}  // namespace telenano::app::gui
