// [SECTION] Surface tactile feedback (Sec. 6.7.2, Figs. 6.19-6.21): the tip
// is in contact; the operator draws a path on the 2-D view and the tip
// follows it at a speed within Eq. 5.6 (v <= Delta_L f_m), while the master
// lets the finger feel the heights; the felt height and force are plotted
// along the path.
#include <algorithm>
#include <cmath>

#include "app/gui/app.hpp"
#include "app/gui/mode_panel.hpp"
#include "app/gui/style.hpp"
#include "app/gui/window.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {
double path_length(const std::vector<Eigen::Vector2d>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}
}  // namespace

void GuiApp::tactile_controls() {
  mode_heading(window_.fonts(), "Surface tactile feedback", "Sec. 6.7.2: feel the topography along a path",
               "The tip starts in contact. Drag on the 2-D view to draw a path, then follow it.");
  ImGui::Spacing();

  // The path.
  const double length = path_length(path_m_);
  ImGui::Text("path: %zu points, %s", path_m_.size(), core::format_si(length, "m", 3).c_str());
  const bool following = live_ && live_->following_path();
  const bool can_follow = path_m_.size() >= 2 && live_ && !replay_;
  if (!can_follow) ImGui::BeginDisabled();
  if (ImGui::Button(following ? "Restart path" : "Follow path", {150, 0})) {
    path_history_.clear(path_m_.front());
    live_->follow_path(path_m_, path_speed_m_per_s_);
  }
  if (!can_follow) ImGui::EndDisabled();
  probe_.item("follow");
  ImGui::SameLine();
  if (ImGui::Button("Stop", {70, 0}) && live_) live_->follow_path({}, 0);
  ImGui::SameLine();
  if (ImGui::Button("Clear", {-1, 0})) path_m_.clear();
  if (following || (live_ && live_->path_progress() > 0)) {
    const double progress = live_ ? live_->path_progress() : 0;
    const double eta = path_speed_m_per_s_ > 0 ? (1 - progress) * length / path_speed_m_per_s_ : 0;
    char overlay[48];
    std::snprintf(overlay, sizeof overlay, "%.0f %%  (%.0f s left)", 100 * progress, eta);
    ImGui::ProgressBar(float(progress), {-1, 0}, overlay);
  }

  // Speed, bounded by Eq. 5.6.
  if (setup_) {
    const double f_m = setup_->scaling_report.bandwidth_Hz;
    double feature = setup_->feature_length_m;
    ImGui::TextDisabled("feature ΔL");
    ImGui::SameLine(110);
    ImGui::SetNextItemWidth(110);
    if (ImGui::InputDouble("##feature", &feature, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) && feature > 0 &&
        std::isfinite(feature)) {
      setup_->feature_length_m = std::min(feature, 1e-3);
      setup_->speed_limit_m_per_s = haptics::scan_speed_limit(setup_->feature_length_m, f_m);
    }
    ImGui::SameLine();
    ImGui::TextDisabled("m");
    const double limit = setup_->speed_limit_m_per_s;
    path_speed_m_per_s_ = std::clamp(path_speed_m_per_s_, 0.02 * limit, limit);
    ImGui::TextDisabled("speed");
    ImGui::SameLine(110);
    ImGui::SetNextItemWidth(-1);
    double lo = 0.02 * limit;
    const std::string fmt = core::format_si(path_speed_m_per_s_, "m/s", 3);
    ImGui::SliderScalar("##speed", ImGuiDataType_Double, &path_speed_m_per_s_, &lo, &setup_->speed_limit_m_per_s, fmt.c_str());
    probe_.item("speed");
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("Eq. 5.6: v ≤ ΔL·f_m = %s × %.3g Hz = %s", core::format_si(setup_->feature_length_m, "m", 3).c_str(),
                        f_m, core::format_si(limit, "m/s", 3).c_str());
    ImGui::PopTextWrapPos();
  }

  // The finger holds a force (the tip keeps pressing).
  ImGui::TextDisabled("finger");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  double held = master_.held_force_N();
  const double lo = 0, hi = 2;
  if (ImGui::SliderScalar("##hold", ImGuiDataType_Double, &held, &lo, &hi, "%.2f N")) {
    master_.set_held_force(held);
    held_force_N_ = held;
  }
  MasterView v = latest_master_view(history_, setup_.get());
  v.cursor_m = have_snap_ ? snap_.cursor_m : v.x_m_m;
  const bool keys = !ImGui::GetIO().WantTextInput && !replay_;
  master_.draw(v, {ImGui::GetContentRegionAvail().x, 230}, keys, window_.fonts().large);
  probe_.rect("master", master_.rect());
  if (ImGui::CollapsingHeader("Session")) session_controls();
}

void GuiApp::tactile_views_input(const ViewInput2D& input) {
  if (replay_) return;
  const core::HeightMap& m = views_->map_info();
  const double step = 0.004 * std::max(m.xreal_m, m.yreal_m);
  if (input.drag_started && input.drag_m) {
    path_m_ = {*input.drag_m};
    drawing_path_ = true;
  } else if (drawing_path_ && input.drag_m && !path_m_.empty() && (path_m_.back() - *input.drag_m).norm() >= step) {
    path_m_.push_back(*input.drag_m);
  }
  if (input.drag_ended) {
    drawing_path_ = false;
    if (path_m_.size() < 2) path_m_.clear();
  }
}

void GuiApp::tactile_plots(ImVec2 size) {
  fill_time_plots();
  const PathHistory& p = path_history_;
  std::vector<double> surface(p.surface.size());
  for (std::size_t i = 0; i < p.surface.size(); ++i) surface[i] = p.surface[i] - p.surface.front();
  plot_path_height_.series = {{"sample (from start)", "surface_height_m", colors::surface, p.s, surface},
                              {"α_p·x_m (felt)", "alpha_p_x_m_m", colors::master, p.s, p.alpha_p_x_m, true},
                              {"stage z", "stage_z_m", colors::slave, p.s, p.stage_z}};
  plot_path_force_.series = {{"α_f·F_s", "alpha_f_F_s_N", colors::slave, p.s, p.alpha_f_F_s},
                             {"F_m", "F_m_N", colors::master, p.s, p.F_m, true}};
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w = std::floor((size.x - 2 * gap) / 3);
  plot_path_height_.draw("##path height", {w, size.y});
  probe_.rect("plot_path_height", plot_path_height_.rect());
  ImGui::SameLine();
  plot_path_force_.draw("##path force", {w, size.y});
  probe_.rect("plot_path_force", plot_path_force_.rect());
  ImGui::SameLine();
  plot_forces_.draw("##forces", {size.x - 2 * w - 2 * gap, size.y});
  probe_.rect("plot_forces", plot_forces_.rect());
  for (Plot* q : {&plot_path_height_, &plot_path_force_, &plot_forces_}) handle_plot_exports(*q);
}

}  // namespace telenano::app::gui
