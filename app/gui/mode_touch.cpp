#include "app/gui/mode_touch.hpp"

#include <algorithm>
#include <cmath>

#include "app/gui/mode_panel.hpp"
#include "app/gui/style.hpp"

namespace telenano::app::gui {

TouchMode::TouchMode(ModeHost& host, SessionHost& session)
    : host_(host), session_(session), plot_curve_("F_s(h) near the sample", {"h", "m"}, {"F_s", "N"}) {
  plot_curve_.export_dir = host.out_dir();
}

void TouchMode::enter() {
  // A tactile scenario has no start gap to touch from: the tele-touch one.
  if (session_.tactile_scenario()) session_.load_scenario("touch-si");
  else if (!session_.live() && !session_.opening() && session_.error().empty()) session_.start();
  session_.show_views(host_.views());  // now, not in the first frame (its OM image takes a while)
}

void TouchMode::pull() { session_.show_views(host_.views()); }

void TouchMode::controls() {
  mode_heading(host_.fonts(), "Tele-touch", "Sec. 6.7.1: feel the tip touch the sample",
               "Push the finger (drag down on the master, wheel, or Up/Down; Space lets go).");
  // An observer sees the remote session and commands nothing: said here, the controls off.
  const bool observing = session_.observing();
  if (observing) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored({1.f, 0.75f, 0.3f, 1.f}, "Observing %s: read-only, the controls are off (observers cannot command)",
                       session_.observed().c_str());
    ImGui::PopTextWrapPos();
    host_.probe().item("observer_notice");
  }
  MasterView v = session_.master_view();
  if (!session_.snapshot()) v.cursor_m += v.operator_force_N / 500.0;  // a replay: the spring's stretch
  const bool replaying = session_.replaying();
  const bool keys = !ImGui::GetIO().WantTextInput && !replaying && !observing;
  if (replaying || observing) ImGui::BeginDisabled();
  session_.master_widget().draw(v, {ImGui::GetContentRegionAvail().x, 300}, keys, host_.fonts().large);
  if (replaying || observing) ImGui::EndDisabled();
  host_.probe().rect("master", session_.master_widget().rect());
  host_.probe().rect("force_gauge", session_.master_widget().gauge_rect());
  ImGui::Spacing();
  if (observing) ImGui::BeginDisabled();
  if (ImGui::CollapsingHeader("Slave", ImGuiTreeNodeFlags_DefaultOpen)) chooser_.draw(session_, host_.probe());
  if (ImGui::CollapsingHeader("Session", ImGuiTreeNodeFlags_DefaultOpen)) session_.controls(false);
  if (observing) ImGui::EndDisabled();
}

void TouchMode::views_input(const ViewInput2D& input) {
  // A click on the 2-D view, or on the surface in the 3-D view, moves the tip there.
  std::optional<Eigen::Vector2d> target_m = input.clicked_m;
  if (input.clicked_3d) target_m = input.clicked_3d->position_m.head<2>();
  if (target_m) session_.post({haptics::LoopCommand::Kind::SetTipXY, target_m->x(), target_m->y()});
}

void TouchMode::plots(ImVec2 size) {
  const SignalHistory& h = session_.history();
  // F_s(h) close to the sample (the scenario's window), the last 30 s.
  const double gap_max = session_.setup() ? session_.setup()->scenario.curve_gap_max_m : 100e-9;
  PlotSeries curve{"F_s(h)", "F_s_N", colors::slave, {}, {}, false, true};
  const double t_end = h.t_s.empty() ? 0 : h.t_s.back();
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h.t_s[i] >= t_end - 30 && h.gap_m[i] <= gap_max) {
      curve.x.push_back(h.gap_m[i]);
      curve.y.push_back(h.slave_F_N[i]);
    }
  plot_curve_.series = {curve};
  Plot& positions = session_.positions_plot();
  Plot& forces = session_.forces_plot();
  UiProbe& probe = host_.probe();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w1 = std::floor((size.x - 2 * gap) * 0.37f), w3 = size.x - 2 * w1 - 2 * gap;
  positions.draw("##positions", {w1, size.y});
  probe.rect("plot_positions", positions.rect());
  ImGui::SameLine();
  forces.draw("##forces", {w1, size.y});
  probe.rect("plot_forces", forces.rect());
  probe.rect("plot_forces_data", forces.data_rect());
  ImGui::SameLine();
  plot_curve_.draw("##curve", {w3, size.y});
  probe.rect("plot_curve", plot_curve_.rect());
  for (Plot* p : {&positions, &forces, &plot_curve_}) host_.export_plot(*p);
}

}  // namespace telenano::app::gui
