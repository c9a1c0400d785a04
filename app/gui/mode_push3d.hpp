// 3-DOF tele-push (issue 17, "A 3-DOF master"; thesis Ch. 8's future work):
// the operator moves the tip in x, y (a drag on the 2-D view, the arrow
// keys) and z (the press slider, Page Down / Page Up) through
// the virtual 3-DOF master, and feels the normal force (z) and the lateral
// force read from the torsional signal (x, y) while pushing a particle with
// the Nano Simulator's pushing model (haptics/session/push3d_scenario.hpp:
// the same parts as `telenano teleop --scenario push-3d`). The operator's
// hand on each arm is a spring to a cursor; the 3-D view shows the tip and
// its cantilever (the meshes of assets/meshes/) and the particle, the panel
// the forces as an arrow (lateral) and a bar (normal).
//
// The session runs in real time on a loop thread of its own (as the 1-DOF
// modes' sessions do: FixedRateLoop, SCHED_FIFO when permitted, the app's
// --watchdog-periods, a latched fault zeroes the master's force and holds
// the slave), so the haptic rate does not follow the frame rate. The UI
// thread only posts the cursors (the command queue), drains the ticks (the
// record queue: means, plot, recording) and reads the newest snapshot (loop
// statistics, latched faults). Leaving the mode ends its session.
//
// Record (the top bar, `do record`, --record) writes the session's every
// tick as a push-3d recording (haptics/session/push3d_recording.hpp); the
// replay mode plays one back here: the views, the force display and the plot
// follow the recorded ticks, the controls are off and say so.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"
#include "app/vision/om_synthetic.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/session/push3d_recording.hpp"
#include "haptics/session/push3d_scenario.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::app::gui {

class Push3dMode final : public GuiMode {
 public:
  Push3dMode(ModeHost& host, SessionHost& session);
  ~Push3dMode() override;
  ModeKind kind() const override { return ModeKind::push3d; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  core::Scene scene() const override;
  void views_input(const ViewInput2D& input) override;
  void overlay(ImDrawList* dl) override;
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D  (drag: move the tip)", "OM  optical microscope", 0.62f}; }
  std::optional<ModeStatus> status() const override;
  // push3d cursor X Y Z | target FX FY | z Z | controller vi|frs | restart
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;
  void readouts(UiProbe& probe) const override;
  std::optional<std::string> start_recording(const std::string& path) override;
  void stop_recording() override;
  std::optional<std::pair<std::string, double>> recording() const override;

  // [SECTION] Replay (driven by ReplayMode) ----------------------------------
  // Stops the live session and takes the recording's ticks; "" or why not.
  std::string begin_replay(const haptics::Recording& recording);
  // Feed the ticks up to `t_s` of the recording's time.
  void replay_until(double t_s);
  void replay_restart();
  void end_replay();
  bool replaying() const { return replaying_; }
  // The views set for this mode (map, tip meshes, scales); enter() does it.
  void show_views();

  static constexpr double kPlotChunk_s = 0.02;  // a plot row: the means of this much of the ticks
  static constexpr double kSettle_s = 5;  // push3d_settled: session time since the last cursor move
  // The hand on each arm: a spring to its cursor (N/m, N s/m, N).
  static constexpr double kHandStiffness_N_per_m = 200, kHandDamping_N_s_per_m = 5, kHandMax_N = 2;

 private:
  std::string restart();
  void set_cursor(std::size_t axis, double cursor_m);
  // The master cursor that puts the tip at `tip_m` over the sample (x, y)
  // in free space: the steady position ratio of the controller.
  double cursor_for_tip(std::size_t axis, double tip_m) const;
  void force_display();
  double pushed_m() const;  // the particle from where it started
  // This frame's ticks: recorded (while recording), the latest, the means
  // shown, the plot's row.
  void absorb(const std::vector<haptics::Teleop3dRecord>& rows);
  void clear_signals();
  void update_loop_rate();  // ticks over the last 2 s of wall time

  ModeHost& host_;
  SessionHost& session_;
  haptics::ControllerKind controller_ = haptics::ControllerKind::ForceReflectingServo;
  haptics::Push3dSetup setup_;
  std::array<std::unique_ptr<haptics::SpringOperator>, 3> hands_;
  std::unique_ptr<haptics::Push3dSession> live_;
  std::array<double, 3> cursor_m_{};
  haptics::Teleop3dRecord latest_{};
  // The ticks of the last frame (through the loop's record queue) and their
  // means: the forces shown and read out (the per-tick deflection noise,
  // some 20 nN through the stiff in-plane directions, averages out).
  std::unique_ptr<haptics::Teleop3dRecordQueue> records_;
  std::vector<haptics::Teleop3dRecord> frame_rows_;  // this frame's (reused)
  // What the views and the felt forces need, from the live slave or the recording.
  std::array<double, 3> alpha_f_{};
  double particle_radius_m_ = 0, tip_radius_m_ = 0;
  // Recording.
  std::unique_ptr<haptics::RecordingWriter> writer_;
  haptics::Push3dRecordingMeta writer_meta_;
  double writer_t0_s_ = 0;
  // Replay.
  bool replaying_ = false;
  std::vector<haptics::Teleop3dRecord> replay_rows_;
  std::size_t replay_next_ = 0;
  // Pushes seen in the ticks (rising edges of the particle contact).
  int pushes_ = 0;
  bool last_particle_contact_ = false;
  // The loop's newest snapshot and its measured rate.
  haptics::Teleop3dSnapshot snap_{};
  std::deque<std::pair<double, std::uint64_t>> tick_samples_;  // (wall s, ticks)
  double loop_rate_measured_hz_ = 0;
  std::array<double, 3> felt_mean_N_{}, hand_mean_N_{};
  std::string error_;
  core::HeightMap map_;
  Eigen::Vector2d particle_start_m_{0, 0};
  bool dragging_ = false;
  double om_next_s_ = 0;  // UI time of the next OM frame
  vision::OmOptions om_;  // the last OM frame's
  double cursor_changed_s_ = 0;  // session time of the last cursor move
  // The signals of the plot (time, felt and operator forces per axis).
  std::vector<double> t_s_;
  std::array<std::vector<double>, 3> felt_N_, hand_N_;
  Plot plot_;
};

}  // namespace telenano::app::gui
