// Surface tactile feedback (Sec. 6.7.2, Figs. 6.19-6.21): the tip is in
// contact; the operator draws a path on the 2-D view and the tip follows it
// at a speed within Eq. 5.6 (v <= Delta_L f_m), while the master lets the
// finger feel the heights; the felt height and force are plotted along the
// path.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"

namespace telenano::app::gui {

class TactileMode final : public GuiMode {
 public:
  TactileMode(ModeHost& host, SessionHost& session);
  ModeKind kind() const override { return ModeKind::tactile; }
  void enter() override;
  void leave() override;
  void pull() override;
  void controls() override;
  core::Scene scene() const override { return session_.scene(true); }
  void views_input(const ViewInput2D& input) override;
  void overlay(ImDrawList* dl) override { session_.draw_gap_label(dl, host_.views()); }
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D  (drag to draw the path)"}; }
  // path FX0 FY0 FX1 FY1 ..., follow [SPEED]
  std::optional<std::string> action(const std::string& name, const std::vector<std::string>& args) override;

 private:
  ModeHost& host_;
  SessionHost& session_;
  std::vector<Eigen::Vector2d> path_m_;  // the drawn path (sample metres)
  bool drawing_path_ = false;
  Plot plot_path_height_, plot_path_force_;
};

}  // namespace telenano::app::gui
