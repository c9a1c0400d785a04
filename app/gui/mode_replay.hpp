// Replay: a recording of a tele-touch, tactile or 3-DOF push session
// (haptics/session/recording.hpp) played back in the views and plots of the
// mode it was made in, at 1×, 2×, 5× or 10×, with pause and restart. The
// recorded mode draws (controls, scene, plots) from the rows the replay
// feeds it (the shared session's in place of the loop's; the 3-DOF push
// mode's ticks in place of its session's); the views take no input meanwhile.
// "Back to live" (or another mode) ends it and restarts the live session.
#pragma once

#include <memory>
#include <string>

#include "app/gui/mode.hpp"
#include "app/gui/mode_push3d.hpp"
#include "app/gui/session_host.hpp"
#include "haptics/session/recording.hpp"

namespace telenano::app::gui {

// The replay speeds `--replay-speed` and `do replay FILE SPEED` accept.
inline constexpr double kMinReplaySpeed = 0.1, kMaxReplaySpeed = 100;

class ReplayMode final : public GuiMode {
 public:
  // `touch`, `tactile` and `push3d` draw the recordings made in them.
  ReplayMode(ModeHost& host, SessionHost& session, GuiMode& touch, GuiMode& tactile, Push3dMode& push3d);
  ModeKind kind() const override { return ModeKind::replay; }
  ModeKind shown_as() const override { return recorded_->kind(); }
  void enter() override;
  void leave() override;
  void readouts(UiProbe& probe) const override;
  void pull() override;
  void controls() override;
  core::Scene scene() const override { return recorded_->scene(); }
  void overlay(ImDrawList* dl) override { recorded_->overlay(dl); }
  void plots(ImVec2 size) override { recorded_->plots(size); }
  ModeLayout layout() const override { return recorded_->layout(); }
  std::optional<ModeStatus> status() const override;
  // replay FILE [SPEED], live
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;

  // Reads the recording and sets the session up for it ("" or why not);
  // the caller then switches to this mode.
  std::string open(const std::string& path);
  void set_speed(double speed) { speed_ = speed; }

 private:
  // The replay's clock and position set for `rec` (open's last step).
  std::string start(std::unique_ptr<haptics::Recording> rec, const std::string& path);
  ModeHost& host_;
  SessionHost& session_;
  GuiMode& touch_;
  GuiMode& tactile_;
  Push3dMode& push3d_;
  GuiMode* recorded_;  // the mode the recording was made in
  std::unique_ptr<haptics::Recording> recording_;
  std::string path_;
  double speed_ = 1, t_s_ = 0, wall_s_ = 0;
  std::size_t next_ = 0;
  bool paused_ = false;
};

}  // namespace telenano::app::gui
