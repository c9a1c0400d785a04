// Tele-touch (Sec. 6.7.1, Fig. 6.13): the operator drives the tip's z
// through the virtual master and feels the force; a click on the 2-D view
// (or on the surface in the 3-D view) moves the tip there; the slave chooser
// picks what the session drives (the simulator, a rig, a slave-serve). Live plots of x_m
// and the scaled slave, F_m and α_f·F_s, and the F-h curve (Figs. 6.17, 6.18).
#pragma once

#include "app/gui/mode.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/session_host.hpp"
#include "app/gui/slave_chooser.hpp"

namespace telenano::app::gui {

class TouchMode final : public GuiMode {
 public:
  TouchMode(ModeHost& host, SessionHost& session);
  ModeKind kind() const override { return ModeKind::touch; }
  void enter() override;
  void pull() override;
  void controls() override;
  core::Scene scene() const override { return session_.scene(false); }
  void views_input(const ViewInput2D& input) override;
  void overlay(ImDrawList* dl) override { session_.draw_gap_label(dl, host_.views()); }
  void plots(ImVec2 size) override;
  ModeLayout layout() const override { return {"2-D  (click: move the tip)"}; }

 private:
  ModeHost& host_;
  SessionHost& session_;
  Plot plot_curve_;
  SlaveChooser chooser_;
};

}  // namespace telenano::app::gui
