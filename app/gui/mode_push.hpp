// Pushing (thesis Sec. 7.5.2, issue 7): the OM panel is a touch panel. The
// operator calibrates the rig (Eq. 7.14 frame, surface tilt, tip position
// of Eq. 7.15, T1), clicks a particle (detected by the chosen method),
// clicks its target (or drags a line of targets), sees the plan (order,
// approach side, detours) over the image and runs T3 for every leg. During
// a push the modelled particle position (the predictive display) is
// animated in the 3-D, 2-D and OM views; after it, the post-push image says
// where the particle went. The engine is app/tasks/push_workbench.hpp (a
// worker thread: the UI keeps drawing while the rig runs); the frames come
// from the rig's synthetic camera, a camera or a video file (detection only).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"
#include "app/tasks/push_workbench.hpp"
#include "app/vision/frame_source.hpp"
#include "app/vision/om_camera.hpp"

namespace telenano::app::gui {

class PushMode final : public GuiMode {
 public:
  PushMode(ModeHost& host, SessionHost& session);
  ~PushMode() override;
  ModeKind kind() const override { return ModeKind::push; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  core::Scene scene() const override;
  void views_input(const ViewInput2D& input) override;
  void overlay(ImDrawList* dl) override;
  void plots(ImVec2 size) override;
  ModeLayout layout() const override;
  std::optional<ModeStatus> status() const override;
  // push calibrate|run|abort|clear|restart|method M|targets pairs|line|speed X|source S
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;
  void readouts(UiProbe& probe) const override;

 private:
  // The plan in frozen-image pixels (drawn while the worker owns the session).
  struct PlanLegPx {
    Eigen::Vector2d from, to, landing;
    int order = 0, leg = 0, legs = 1;
    double approach_deg = 0, length_m = 0;
  };
  // The UI's rates while pushing: frames drawn and OM frames shown.
  struct PushStats {
    double fps_sum = 0;
    std::uint64_t fps_frames = 0, om_frames = 0;
    double om_seconds = 0;  // UI time while pushing (the OM panel's frame rate)
  };
  void restart();
  void clear_picks();
  void replan();
  void click(const Eigen::Vector2d& px);
  std::string open_source(const vision::FrameSourceSpec& spec);
  bool synthetic() const { return source_.kind == vision::FrameSourceSpec::Kind::synthetic; }
  void calibration_table();

  ModeHost& host_;
  SessionHost& session_;  // stopped here: the teleoperation loop has nothing to do
  std::unique_ptr<tasks::PushWorkbench> rig_;
  tasks::PushLive live_;
  std::uint64_t frame_serial_ = 0;
  core::Image frame_;  // what the OM panel shows
  core::HeightMap map_;  // the substrate the 3-D and 2-D views show
  // The operator's picks, the plan, what the status line says.
  std::vector<tasks::PushPick> picks_;
  std::vector<Eigen::Vector2d> pick_m_;  // the picks in the sample frame (the 3-D and 2-D views)
  int pending_ = -1;                     // the pick waiting for its target click
  std::optional<tasks::PushPlanView> plan_;
  std::vector<PlanLegPx> plan_px_;
  std::string plan_why_, message_;
  bool message_error_ = false;
  // Every particle detected on the frozen image (after each job), and those
  // of them not picked: frozen-image pixels (the planner's obstacles) and
  // the sample frame (drawn neutral in the 3-D and 2-D views).
  std::vector<Eigen::Vector2d> seen_px_, other_px_, other_m_;
  // How clicks and targets work, and the speed.
  vision::DetectMethod method_ = vision::DetectMethod::components;
  bool line_targets_ = false;
  std::optional<std::array<Eigen::Vector2d, 2>> line_px_;
  double speed_ = 5;
  // The run: legs reported so far, whether a run or a job is going.
  std::size_t legs_seen_ = 0;
  bool ran_ = false, was_busy_ = false;
  std::optional<vision::Detection> last_detection_;
  std::optional<Eigen::Vector2d> last_click_px_;
  Eigen::Vector2d tip_px_{0, 0};  // the calibrated tip pixel (read while idle)
  // The frame source: the rig's synthetic camera, or a camera or a file.
  vision::FrameSourceSpec source_;
  std::unique_ptr<vision::FrameSource> camera_;
  double camera_next_s_ = 0;
  int camera_index_ = 0;
  char video_path_[512] = {};
  PushStats stats_;
  int overlay_items_ = 0;
  Plot plot_;
};

}  // namespace telenano::app::gui
