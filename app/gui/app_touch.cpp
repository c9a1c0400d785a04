// [SECTION] Tele-touch (Sec. 6.7.1, Fig. 6.13): the operator drives the tip's
// z through the virtual master and feels the force; live plots of x_m and the
// scaled slave, F_m and alpha_f F_s, and the F-h curve (Figs. 6.17, 6.18).
#include <algorithm>
#include <cmath>

#include "app/gui/app.hpp"
#include "app/gui/mode_panel.hpp"
#include "app/gui/style.hpp"
#include "app/gui/window.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {

bool input_si(const char* label, double& value, const char* unit, double min, double max, const char* format = "%.4g") {
  ImGui::SetNextItemWidth(110);
  double v = value;
  const bool changed = ImGui::InputDouble(label, &v, 0, 0, format, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  ImGui::TextDisabled("%s", unit);
  if (changed && std::isfinite(v)) value = std::clamp(v, min, max);
  return changed;
}

const char* contact_model_label(physics::ContactModelKind k) {
  switch (k) {
    case physics::ContactModelKind::hertz: return "Hertz";
    case physics::ContactModelKind::dmt: return "DMT";
    case physics::ContactModelKind::jkr: return "JKR";
    case physics::ContactModelKind::md: return "Maugis-Dugdale";
  }
  return "?";
}

}  // namespace

void GuiApp::session_controls() {
  const bool tactile = mode_ == Mode::tactile;
  // Scenario (the thesis experiment the session starts from).
  ImGui::TextDisabled("scenario");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  const std::string current = setup_ ? setup_->scenario.name : choices_.scenario;
  if (ImGui::BeginCombo("##scenario", current.c_str())) {
    for (const auto& s : training_scenarios()) {
      if ((s.rfind("tactile", 0) == 0) != tactile) continue;
      if (ImGui::Selectable(s.c_str(), s == current)) load_scenario(s);
    }
    ImGui::EndCombo();
  }
  probe_.item("scenario");

  // Controller and gains (a restart applies them).
  ImGui::TextDisabled("controller");
  ImGui::SameLine(110);
  bool restart = false;
  if (ImGui::RadioButton("FRS", choices_.controller == haptics::ControllerKind::ForceReflectingServo)) {
    choices_.controller = haptics::ControllerKind::ForceReflectingServo;
    restart = true;
  }
  ImGui::SameLine();
  if (ImGui::RadioButton("VI", choices_.controller == haptics::ControllerKind::VirtualImpedance)) {
    choices_.controller = haptics::ControllerKind::VirtualImpedance;
    restart = true;
  }
  probe_.item("controller");
  if (choices_.controller == haptics::ControllerKind::VirtualImpedance) {
    restart |= input_si("M_v", choices_.vi.M_v_kg, "kg", 1e-4, 100);
    restart |= input_si("B_v", choices_.vi.B_v_N_s_per_m, "N s/m", 0, 1e4);
    restart |= input_si("K_v", choices_.vi.K_v_N_per_m, "N/m", 0, 1e5);
    restart |= input_si("K_f", choices_.vi.K_f, "", 0, 1e3);
  } else {
    restart |= input_si("K_p", choices_.frs.K_p, "", 0, 1e3);
    restart |= input_si("K_v", choices_.frs.K_v_s, "s", 0, 10);
    restart |= input_si("K_f", choices_.frs.K_f, "", 0, 1e3);
  }
  // Contact model.
  ImGui::TextDisabled("contact");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##contact", contact_model_label(choices_.contact_model))) {
    for (auto k : {physics::ContactModelKind::hertz, physics::ContactModelKind::dmt, physics::ContactModelKind::jkr,
                   physics::ContactModelKind::md})
      if (ImGui::Selectable(contact_model_label(k), k == choices_.contact_model)) choices_.contact_model = k, restart = true;
    ImGui::EndCombo();
  }
  probe_.item("contact_model");
  if (!tactile) {
    double gap = choices_.initial_gap_m > 0 ? choices_.initial_gap_m : (setup_ ? setup_->config.slave.initial_gap_m : 0);
    if (input_si("start gap", gap, "m", 1e-10, 50e-6, "%.3g")) choices_.initial_gap_m = gap, restart = true;
  }

  // Scaling: the rule, the factors (live: no restart needed).
  ImGui::Separator();
  ImGui::TextDisabled("scaling");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##rule", scaling_rule_label(choices_.scaling_rule))) {
    for (auto k : {ScalingRuleKind::scenario, ScalingRuleKind::structural, ScalingRuleKind::surface, ScalingRuleKind::heuristic,
                   ScalingRuleKind::custom})
      if (ImGui::Selectable(scaling_rule_label(k), k == choices_.scaling_rule)) {
        choices_.scaling_rule = k;
        if (setup_) {
          const haptics::LinearScaling s = k == ScalingRuleKind::scenario
                                               ? setup_->scenario.scaling
                                               : scaling_for_rule(k, setup_->scaling_report, choices_.custom_scaling);
          choices_.custom_scaling = s;
          setup_->scaling = s;
          history_.alpha_p = s.alpha_p;
          if (live_) live_->post({haptics::LoopCommand::Kind::SetScaling, s.alpha_p, s.alpha_f});
        }
      }
    ImGui::EndCombo();
  }
  probe_.item("scaling_rule");
  haptics::LinearScaling s = setup_ ? setup_->scaling : choices_.custom_scaling;
  bool scaling_changed = false;
  if (choices_.scaling_rule == ScalingRuleKind::custom) {
    scaling_changed |= input_si("α_p", s.alpha_p, "m/m", 1e-15, 1e3, "%.3g");
    scaling_changed |= input_si("α_f", s.alpha_f, "N/N", 1e-3, 1e18, "%.3g");
  } else {
    ImGui::Text("α_p = %.3g   α_f = %.3g", s.alpha_p, s.alpha_f);
  }
  if (scaling_changed && setup_) {
    choices_.custom_scaling = s;
    setup_->scaling = s;
    history_.alpha_p = s.alpha_p;
    if (live_) live_->post({haptics::LoopCommand::Kind::SetScaling, s.alpha_p, s.alpha_f});
  }
  if (setup_) {
    const auto& r = setup_->scaling_report;
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("Goldfarb L = %.3g; heuristic α_f = %.3g (Eq. 5.3)", r.L, r.heuristic.alpha_f);
    ImGui::PopTextWrapPos();
  }
  bool damping = setup_ && setup_->config.teleop.safety.passivity_damping;
  if (ImGui::Checkbox("passivity damping", &damping) && setup_) {
    setup_->config.teleop.safety.passivity_damping = damping;
    if (live_) live_->post({haptics::LoopCommand::Kind::SetPassivityDamping, damping ? 1.0 : 0.0});
  }

  ImGui::Separator();
  if (ImGui::Button("Restart session", {-1, 0}) || restart) start_session();
  probe_.item("restart");
  if (live_) {
    ImGui::TextDisabled("loop: %s", live_->session().scheduling().c_str());
    if (!live_->session().device_message().empty()) ImGui::TextWrapped("%s", live_->session().device_message().c_str());
  }
  if (setup_)
    for (const auto& note : setup_->scenario.notes) {
      ImGui::PushTextWrapPos(0);
      ImGui::TextDisabled("• %s", note.c_str());
      ImGui::PopTextWrapPos();
    }
}

void GuiApp::touch_controls() {
  mode_heading(window_.fonts(), "Tele-touch", "Sec. 6.7.1: feel the tip touch the sample",
               "Push the finger (drag down on the master, wheel, or Up/Down; Space lets go).");
  MasterView v = latest_master_view(history_, setup_.get());
  v.cursor_m = have_snap_ ? snap_.cursor_m : v.x_m_m + v.F_m_N / 500.0;
  const bool keys = !ImGui::GetIO().WantTextInput && !replay_;
  if (replay_) ImGui::BeginDisabled();
  master_.draw(v, {ImGui::GetContentRegionAvail().x, 300}, keys, window_.fonts().large);
  if (replay_) ImGui::EndDisabled();
  probe_.rect("master", master_.rect());
  probe_.rect("force_gauge", master_.gauge_rect());
  ImGui::Spacing();
  if (ImGui::CollapsingHeader("Session", ImGuiTreeNodeFlags_DefaultOpen)) session_controls();
}

void GuiApp::fill_time_plots() {
  plot_positions_.series.resize(2);
  plot_positions_.series[0] = {"x_m", "x_m_m", colors::master, history_.t, history_.x_m, true};
  plot_positions_.series[1] = {"x_s/α_p", "stage_z_over_alpha_p_m", colors::slave, history_.t, history_.x_s_over_alpha_p};
  plot_forces_.series.resize(2);
  plot_forces_.series[0] = {"F_m", "F_m_N", colors::master, history_.t, history_.F_m, true};
  plot_forces_.series[1] = {"α_f·F_s", "alpha_f_F_s_N", colors::slave, history_.t, history_.alpha_f_F_s};
  for (Plot* p : {&plot_positions_, &plot_forces_}) {
    p->markers.clear();
    for (double t : history_.contact_times) p->markers.push_back({t, colors::contact, "contact"});
  }
}

void GuiApp::touch_plots(ImVec2 size) {
  fill_time_plots();
  // F_s(h) close to the sample (the scenario's window), the last 30 s.
  const double gap_max = setup_ ? setup_->scenario.curve_gap_max_m : 100e-9;
  PlotSeries curve{"F_s(h)", "F_s_N", colors::slave, {}, {}, false, true};
  const double t_end = history_.t.empty() ? 0 : history_.t.back();
  for (std::size_t i = 0; i < history_.size(); ++i)
    if (history_.t[i] >= t_end - 30 && history_.gap[i] <= gap_max) {
      curve.x.push_back(history_.gap[i]);
      curve.y.push_back(history_.F_s[i]);
    }
  plot_curve_.series = {curve};
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w1 = std::floor((size.x - 2 * gap) * 0.37f), w3 = size.x - 2 * w1 - 2 * gap;
  plot_positions_.draw("##positions", {w1, size.y});
  probe_.rect("plot_positions", plot_positions_.rect());
  ImGui::SameLine();
  plot_forces_.draw("##forces", {w1, size.y});
  probe_.rect("plot_forces", plot_forces_.rect());
  probe_.rect("plot_forces_data", plot_forces_.data_rect());
  ImGui::SameLine();
  plot_curve_.draw("##curve", {w3, size.y});
  probe_.rect("plot_curve", plot_curve_.rect());
  for (Plot* p : {&plot_positions_, &plot_forces_, &plot_curve_}) handle_plot_exports(*p);
}

}  // namespace telenano::app::gui
