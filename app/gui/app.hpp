// The telenano desktop app (issue 6): one window, the Nano Visulator's three
// views side by side (render/layout.hpp), controls on the left, live plots
// below, status and faults always on top. Training mode by default: the
// virtual master, the Nano Simulator slave and a virtual sample.
//
// GuiApp keeps the window, the shared views, the top bar, the status bar,
// the fault banner, toasts, screenshots and the script's hooks; the modes
// (app/gui/mode.hpp: tele-touch, surface tactile, file viewer, pushing,
// replay) fill the rest, one active at a time. The teleoperation modes
// share one session (app/gui/session_host.hpp).
//
// Threads: the loop (haptics::TeleopSession) and the link (haptics/session/
// live_session) run the teleoperation, the pushing mode's workbench its
// worker and camera threads; this class and the modes run on the UI thread
// only. Each frame the modes copy the newest snapshot and the new rows (or
// the workbench's published state), then draw from their own copies
// (STYLE.md, MuJoCo's habit): nothing drawn is shared.
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/file_browser.hpp"
#include "app/gui/mode.hpp"
#include "app/gui/probe.hpp"
#include "app/gui/script.hpp"
#include "app/gui/session_host.hpp"
#include "app/gui/views.hpp"
#include "physics/core/json.hpp"

namespace telenano::app::gui {

class GuiWindow;
class ReplayMode;
class ViewerMode;

struct GuiOptions {
  std::string file;                // open in the file viewer
  ModeKind mode = ModeKind::touch;
  std::string scenario;            // "" = the mode's default
  std::string record;              // record the session from the start to this file
  std::string replay;              // open this recording
  double replay_speed = 1;
  std::string out_dir = "out";     // screenshots, recordings, exports
  SessionOptions session;          // the loop's scheduling and watchdog, the slave
};

class GuiApp final : private ModeHost {
 public:
  GuiApp(GuiWindow& window, const GuiOptions& options);
  ~GuiApp() override;

  // Build this frame's UI (between ImGui::NewFrame and the render).
  void frame(double now_s);
  // After the UI is drawn into the back buffer: pending screenshots.
  void after_render();
  bool quit_requested() const { return quit_; }
  ScriptHooks script_hooks();
  // The numbers a test or report wants at the end: fps, loop rate, misses.
  json::Value summary() const;
  // Why the session could not start ("" when it runs): --slave's opening.
  const std::string& session_error() const { return session_.error(); }

 private:
  // ModeHost: what the modes use of the app.
  const Fonts& fonts() const override;
  ViewPanel& views() override { return *views_; }
  UiProbe& probe() override { return probe_; }
  const FrameClock& clock() const override { return clock_; }
  void toast(const std::string& text, bool error = false) override;
  void export_plot(Plot& plot) override;
  void browse(FileBrowser::Mode mode, const std::string& title, const std::filesystem::path& start,
              std::vector<std::string> extensions, const std::string& file_name,
              std::function<std::string(const std::filesystem::path&)> chosen) override;
  const std::string& out_dir() const override { return options_.out_dir; }
  void switch_mode(ModeKind kind) override;
  ModeKind active_mode() const override { return active_->kind(); }

  GuiMode& mode(ModeKind kind);
  void tick_clock(double now_s);
  void top_bar(float height);
  void status_bar(float y, float height);
  void fault_banner(float y, float height);
  void views_panel(float x, float y, float w, float h);
  void floating_windows();
  void draw_toasts();
  void readouts();
  void request_screenshot(const std::string& path, std::optional<ImVec4> crop = std::nullopt, bool quiet = false);
  std::string script_action(const std::string& name, const std::vector<std::string>& args);
  bool readout_true(const std::string& name) const;
  std::string out_path(const std::string& stem, const std::string& extension) const;
  std::string open_replay(const std::string& path);
  void start_recording(const std::string& path);
  void stop_recording();

  GuiWindow& window_;
  GuiOptions options_;
  bool quit_ = false;
  UiProbe probe_;
  FrameClock clock_;
  std::unique_ptr<ViewPanel> views_;  // the shared 3-D, 2-D and OM views
  SessionHost session_;               // the teleoperation modes' session
  std::vector<std::unique_ptr<GuiMode>> modes_;
  GuiMode* active_ = nullptr;
  ReplayMode* replay_ = nullptr;  // in modes_
  ViewerMode* viewer_ = nullptr;  // in modes_

  // The file browser (one at a time) and what to do with its choice.
  FileBrowser browser_;
  std::function<std::string(const std::filesystem::path&)> browser_chosen_;
  bool show_params_ = false;

  // The graphics rate: frame times over the last 2 s.
  std::deque<double> frame_times_;
  double last_frame_s_ = 0, started_s_ = -1;
  std::uint64_t frames_ = 0;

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
  bool in_script_action_ = false;  // script actions show only error toasts
};

}  // namespace telenano::app::gui
