// The teleoperation session the tele-touch and surface tactile modes share,
// and the replay of their recordings: the training setup (scenario, choices,
// parameter editor), the running haptics::LiveSession (the loop and link
// threads), the newest snapshot the loop published, the log rows as signal
// histories, the virtual master's widget and the two time plots. It lives on
// the UI thread; what crosses to the loop goes through LiveSession (commands
// one way, snapshots and rows the other).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <deque>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/scenario_slave.hpp"
#include "app/gui/master_widget.hpp"
#include "app/gui/mode.hpp"
#include "app/gui/param_editor.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/training.hpp"
#include "haptics/link/observer_client.hpp"
#include "haptics/session/live_session.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/image.hpp"

namespace telenano::app::gui {

// The loop's log rows as columns (SI), for plots and views. Master and
// slave quantities carry their side first (the rule of docs/architecture.md).
struct SignalHistory {
  std::vector<double> t_s, master_x_m, stage_z_over_alpha_p_m, master_F_N, alpha_f_slave_F_N, slave_F_N, gap_m,
      tip_x_m, tip_y_m, surface_m, stage_z_m, alpha_p_master_x_m;
  std::vector<unsigned char> contact;
  std::vector<double> contact_times_s;  // starts of contact (the plots' markers)
  double alpha_p = 1;                   // to express the stage in master units
  void clear();
  void append(const haptics::TeleopRecord& r);
  // Keep at most `keep` rows (drops the oldest in blocks).
  void trim(std::size_t keep);
  std::size_t size() const { return t_s.size(); }
};

// Rows along a followed tactile path, against the distance travelled.
struct PathHistory {
  std::vector<double> s_m, surface_m, alpha_p_master_x_m, stage_z_m, alpha_f_slave_F_N, master_F_N;
  bool started = false;
  double last_x_m = 0, last_y_m = 0;
  // Rows count from the first one at the path's start (the tip jumps there).
  std::optional<Eigen::Vector2d> start_m;
  void clear(std::optional<Eigen::Vector2d> start = std::nullopt) {
    *this = PathHistory{};
    start_m = start;
  }
  void append(const haptics::TeleopRecord& r);
};

struct SessionOptions {
  bool realtime_priority = true;
  int watchdog_periods = 5;  // the loop's watchdog (haptics/loop/fixed_rate_loop.hpp)
  SlaveOptions slave;        // the slave the session drives (--slave; default sim)
  LinkOptions link;          // with net://: the scheme, the emulator, the key (also --observe's)
  std::string observe;       // HOST:PORT: observe that slave-serve's session, read-only (no local session)
};

class SessionHost {
 public:
  SessionHost(ModeHost& host, const SessionOptions& options);
  ~SessionHost();
  SessionHost(const SessionHost&) = delete;
  SessionHost& operator=(const SessionHost&) = delete;

  // [SECTION] The session ---------------------------------------------------
  // A thesis scenario's choices and parameters (haptics/session/scenarios.hpp);
  // `start` (re)starts the session with them.
  void load_scenario(const std::string& scenario, bool start = true);
  // (Re)start with the current choices and the editor's parameters; a
  // failure is error() (shown in the fault banner), not an exception.
  void start();
  void stop();
  // The app's session options (--no-realtime, --watchdog-periods: the 3-DOF mode's loop takes them too).
  const SessionOptions& options() const { return options_; }
  // A rig's approach and the loop's start run on a worker thread (a Nanonis
  // approach takes seconds of real time): start() launches it, pull()
  // takes the running session when it is done (a failure is error()).
  bool opening() const { return opening_.valid(); }
  // "approaching nanonis://...: 1.23 s" while opening ("" otherwise).
  std::string opening_text() const;
  std::uint64_t frames_while_opening() const { return frames_while_opening_; }
  haptics::LiveSession* live() { return live_.get(); }  // nullptr: not running
  const haptics::LiveSession* live() const { return live_.get(); }
  const TrainingSetup* setup() const { return setup_.get(); }
  TrainingChoices& choices() { return choices_; }
  ParamEditor& params() { return params_; }
  const std::string& error() const { return error_; }
  bool tactile_scenario() const { return setup_ && setup_->tactile; }
  void post(const haptics::LoopCommand& command);
  // Tactile: follow `path_m` at the chosen speed (the path history restarts).
  void follow(const std::vector<Eigen::Vector2d>& path_m);
  bool following() const { return live_ && live_->following_path(); }

  // [SECTION] The slave ------------------------------------------------------
  // Drive `slave` (the --slave text: sim, comedi:..., nanonis://, net://):
  // the session restarts on it; it opens on the UI thread (a connection),
  // a rig is approached on the worker (opening()). A failure is error() and
  // no session runs (never the simulator in its place).
  void connect(const std::string& slave);
  // Stop the session and close the slave: nothing runs until connect().
  void disconnect();
  bool disconnected() const { return disconnected_; }
  // Held: a mode has the slave to itself (the calibration wizard); the
  // session stops and start() and connect() start nothing until released.
  void set_held(bool held);
  bool held() const { return held_; }
  const std::string& slave_text() const { return options_.slave.slave; }
  // The slave with its --rig-set and --dry-run (the calibration wizard opens it so).
  const SlaveOptions& slave_options() const { return options_.slave; }
  // Drive `slave` from the next start() on (its --rig-set and --dry-run kept);
  // nothing starts now (the calibration wizard's Apply).
  void choose_slave(const std::string& slave);
  // The slave's status while a session runs on another slave than the
  // session's own simulator (kind, I/O rate, latency, latched faults).
  std::optional<haptics::SlaveStatus> slave_status() const;

  // [SECTION] Observing (--observe) --------------------------------------------
  // A remote session's frames in place of the loop's: the views, plots and
  // master show them; nothing commands (a reset is sent and refused by the
  // server: observer_answer()).
  bool observing() const { return !options_.observe.empty(); }
  const std::string& observed() const { return options_.observe; }
  std::uint64_t observer_frames() const { return observer_ ? observer_->frames() : 0; }
  bool observed_master_connected() const { return observer_ && observer_->frame().master_connected; }
  const std::string& observer_answer() const { return observer_answer_; }
  std::uint64_t refused_commands() const { return refused_commands_; }

  // [SECTION] Once a frame ----------------------------------------------------
  // The newest snapshot and log rows of the running loop; the finger of the
  // master widget pushes when `finger` (the modes that show the master).
  void pull(bool finger);
  // The loop's rate over the last 2 s of wall time.
  void update_loop_rate(double now_s);

  // [SECTION] The views --------------------------------------------------------
  // The session's sample (3-D, 2-D) and its synthetic OM image on `views`;
  // nothing to do while they still show them.
  void show_views(ViewPanel& views);
  // The tip where the rows say it is (its drawn height capped a little above
  // the sample, Eq. 4.3 would put a far tip off screen) and, with `trail`,
  // where it was over the last 5 s.
  core::Scene scene(bool trail) const;
  // The tip's gap ("gap 600 nm", "in contact") beside its ball in the 3-D view.
  void draw_gap_label(ImDrawList* dl, const ViewPanel& views) const;

  // [SECTION] What the loop said ----------------------------------------------
  const haptics::TeleopSnapshot* snapshot() const { return have_snap_ ? &snap_ : nullptr; }
  double measured_rate_hz() const { return loop_rate_measured_hz_; }
  const SignalHistory& history() const { return history_; }
  const PathHistory& path_history() const { return path_history_; }

  // [SECTION] Replays feed recorded rows in place of the loop's ---------------
  // Stops the session and sets up `scenario` (when it is one of the
  // training scenarios) without starting it; "" or why not.
  std::string begin_replay(const std::string& scenario, std::optional<double> alpha_p);
  void replay_row(const haptics::TeleopRecord& row, bool along_path);
  void trim_history() { history_.trim(haptics::LiveSession::kHistoryRows); }
  void replay_restart();
  void end_replay();
  bool replaying() const { return replaying_; }

  // [SECTION] Recording -----------------------------------------------------------
  void start_recording(const std::string& path, ModeKind mode);
  // --record at start-up: the session from its first loop row, or
  // InputError/FileError saying why it cannot be recorded (exit 2).
  void record_from_start(const std::string& path, ModeKind mode);
  void stop_recording();
  bool recording() const { return live_ && live_->recording(); }

  // [SECTION] Widgets the teleoperation modes share ----------------------------
  // Scenario, controller and gains, contact model, start gap, scaling rule
  // and factors, passivity damping, restart (a tactile session: its own
  // scenarios, no start gap).
  void controls(bool tactile);
  // The master as the latest row left it (at rest when empty): the arm's
  // half travel from the setup, the finger's cursor from the snapshot (the
  // arm's position without one).
  MasterView master_view() const;
  MasterWidget& master_widget() { return master_; }
  void hold_finger(double F_N);
  // x_m and x_s/α_p, F_m and α_f·F_s against time, with the contact markers.
  Plot& positions_plot();
  Plot& forces_plot();
  double path_speed_m_per_s() const { return path_speed_m_per_s_; }
  double& path_speed_m_per_s() { return path_speed_m_per_s_; }
  // Delta_L of Eq. 5.6 for this sample (at most 1 mm), and the speed limit with it.
  void set_feature_length(double feature_m);

  // The actions of the session: scenario, finger, release, reset-faults,
  // controller, set, slave (nullopt: not one of them).
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args);

 private:
  json::Value recording_meta(ModeKind mode) const;
  void open_observer();
  void pull_observer();
  void set_scaling(const haptics::LinearScaling& s);

  ModeHost& host_;
  SessionOptions options_;
  TrainingChoices choices_;
  ParamEditor params_;
  std::unique_ptr<TrainingSetup> setup_;
  std::unique_ptr<ScenarioSlave> slave_;  // another slave than the session's own simulator (after setup_: it uses its surface)
  std::unique_ptr<haptics::LiveSession> live_;
  // The opening on its worker: the session it builds, the set and config it
  // builds it from (copies, kept while the session lives), its stop flag and clock.
  void launch_opening(const haptics::SessionConfig& config);
  void adopt_opening(bool wait);
  std::future<std::unique_ptr<haptics::LiveSession>> opening_;
  std::shared_ptr<const physics::Params> opening_params_;
  std::shared_ptr<const haptics::SessionConfig> opening_config_;
  std::atomic<bool> opening_stop_{false};
  std::atomic<double> opening_time_s_{0};
  std::chrono::steady_clock::time_point opening_since_;
  std::uint64_t frames_while_opening_ = 0;
  // The observer's command (a reset) and the server's answer, off the UI thread.
  std::future<std::string> observer_command_;
  std::string error_;
  bool disconnected_ = false;
  bool held_ = false;
  std::unique_ptr<link::ObserverClient> observer_;
  double observer_z0_m_ = 0;           // the first frame's z and tip (the plots start at 0)
  Eigen::Vector2d observer_xy0_m_{0, 0};
  bool observer_started_ = false;
  core::HeightMap observed_map_;  // the remote sample (empty: the scenario's is shown)
  std::string observer_answer_;   // the server's answer to the last command sent
  std::uint64_t refused_commands_ = 0;
  haptics::TeleopSnapshot snap_{};
  bool have_snap_ = false, replaying_ = false;
  std::uint64_t next_row_ = 0;
  std::vector<haptics::TeleopRecord> fresh_;  // this frame's rows (reused)
  SignalHistory history_;
  PathHistory path_history_;
  // The views: the sample's OM image, its height range, the map shown.
  core::Image om_;
  double surface_z_min_m_ = 0, surface_z_max_m_ = 0;
  std::optional<std::uint64_t> shown_map_;  // views().map_serial() when the session's map went up
  MasterWidget master_;
  double held_force_N_ = 0.2;       // the tactile finger's (kept over restarts)
  double path_speed_m_per_s_ = 0;   // the tactile path's (Eq. 5.6 bounds it)
  std::deque<std::pair<double, std::uint64_t>> tick_samples_;  // (wall s, ticks)
  double loop_rate_measured_hz_ = 0;
  Plot plot_positions_, plot_forces_;
};

}  // namespace telenano::app::gui
