#include "app/gui/mode_tactile.hpp"

#include <algorithm>
#include <cmath>

#include "app/gui/mode_panel.hpp"
#include "app/gui/script_actions.hpp"
#include "app/gui/style.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {
double path_length(const std::vector<Eigen::Vector2d>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}
}  // namespace

TactileMode::TactileMode(ModeHost& host, SessionHost& session)
    : host_(host),
      session_(session),
      plot_path_height_("heights along the path", {"s", "m"}, {"z", "m"}),
      plot_path_force_("force along the path", {"s", "m"}, {"F", "N"}) {
  for (Plot* p : {&plot_path_height_, &plot_path_force_}) p->export_dir = host.out_dir();
}

void TactileMode::enter() {
  if (!session_.tactile_scenario()) session_.load_scenario("tactile-grating");
  else if (!session_.live() && !session_.opening() && session_.error().empty()) session_.start();
  session_.show_views(host_.views());  // now, not in the first frame
}

void TactileMode::leave() { host_.views().set_traces({}); }

void TactileMode::pull() {
  session_.show_views(host_.views());
  host_.views().set_traces(path_m_.size() >= 2 ? std::vector<std::vector<Eigen::Vector2d>>{path_m_}
                                               : std::vector<std::vector<Eigen::Vector2d>>{});
}

void TactileMode::controls() {
  mode_heading(host_.fonts(), "Surface tactile feedback", "Sec. 6.7.2: feel the topography along a path",
               "The tip starts in contact. Drag on the 2-D view to draw a path, then follow it.");
  ImGui::Spacing();
  UiProbe& probe = host_.probe();
  haptics::LiveSession* live = session_.live();

  // The path.
  const double length = path_length(path_m_);
  ImGui::Text("path: %zu points, %s", path_m_.size(), core::format_si(length, "m", 3).c_str());
  const bool following = session_.following();
  const bool can_follow = path_m_.size() >= 2 && live && !session_.replaying();
  if (!can_follow) ImGui::BeginDisabled();
  if (ImGui::Button(following ? "Restart path" : "Follow path", {150, 0})) session_.follow(path_m_);
  if (!can_follow) ImGui::EndDisabled();
  probe.item("follow");
  ImGui::SameLine();
  if (ImGui::Button("Stop", {70, 0}) && live) live->follow_path({}, 0);
  ImGui::SameLine();
  if (ImGui::Button("Clear", {-1, 0})) path_m_.clear();
  const double speed = session_.path_speed_m_per_s();
  if (following || (live && live->path_progress() > 0)) {
    const double progress = live ? live->path_progress() : 0;
    const double eta = speed > 0 ? (1 - progress) * length / speed : 0;
    char overlay[48];
    std::snprintf(overlay, sizeof overlay, "%.0f %%  (%.0f s left)", 100 * progress, eta);
    ImGui::ProgressBar(float(progress), {-1, 0}, overlay);
  }

  // Speed, bounded by Eq. 5.6.
  if (const TrainingSetup* setup = session_.setup()) {
    const double f_m = setup->scaling_report.bandwidth_Hz;
    double feature = setup->feature_length_m;
    ImGui::TextDisabled("feature ΔL");
    ImGui::SameLine(110);
    ImGui::SetNextItemWidth(110);
    if (ImGui::InputDouble("##feature", &feature, 0, 0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue))
      session_.set_feature_length(feature);
    ImGui::SameLine();
    ImGui::TextDisabled("m");
    double limit = setup->speed_limit_m_per_s;
    double& v = session_.path_speed_m_per_s();
    v = std::clamp(v, 0.02 * limit, limit);
    ImGui::TextDisabled("speed");
    ImGui::SameLine(110);
    ImGui::SetNextItemWidth(-1);
    double lo = 0.02 * limit;
    const std::string fmt = core::format_si(v, "m/s", 3);
    ImGui::SliderScalar("##speed", ImGuiDataType_Double, &v, &lo, &limit, fmt.c_str());
    probe.item("speed");
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("Eq. 5.6: v ≤ ΔL·f_m = %s × %.3g Hz = %s", core::format_si(setup->feature_length_m, "m", 3).c_str(),
                        f_m, core::format_si(limit, "m/s", 3).c_str());
    ImGui::PopTextWrapPos();
  }

  // The finger holds a force (the tip keeps pressing).
  ImGui::TextDisabled("finger");
  ImGui::SameLine(110);
  ImGui::SetNextItemWidth(-1);
  MasterWidget& master = session_.master_widget();
  double held = master.held_force_N();
  const double lo = 0, hi = 2;
  if (ImGui::SliderScalar("##hold", ImGuiDataType_Double, &held, &lo, &hi, "%.2f N")) session_.hold_finger(held);
  const bool keys = !ImGui::GetIO().WantTextInput && !session_.replaying();
  master.draw(session_.master_view(), {ImGui::GetContentRegionAvail().x, 230}, keys, host_.fonts().large);
  probe.rect("master", master.rect());
  if (ImGui::CollapsingHeader("Session")) session_.controls(true);
}

void TactileMode::views_input(const ViewInput2D& input) {
  // A drag on the 2-D view draws the path.
  const core::HeightMap& m = host_.views().map_info();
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
  // A click on the surface in the 3-D view moves the tip there while no path is followed.
  if (input.clicked_3d && !session_.following())
    session_.post({haptics::LoopCommand::Kind::SetTipXY, input.clicked_3d->position_m.x(), input.clicked_3d->position_m.y()});
}

void TactileMode::plots(ImVec2 size) {
  const PathHistory& p = session_.path_history();
  std::vector<double> surface(p.surface_m.size());
  for (std::size_t i = 0; i < p.surface_m.size(); ++i) surface[i] = p.surface_m[i] - p.surface_m.front();
  plot_path_height_.series = {{"sample (from start)", "surface_height_m", colors::surface, p.s_m, surface},
                              {"α_p·x_m (felt)", "alpha_p_x_m_m", colors::master, p.s_m, p.alpha_p_master_x_m, true},
                              {"stage z", "stage_z_m", colors::slave, p.s_m, p.stage_z_m}};
  plot_path_force_.series = {{"α_f·F_s", "alpha_f_F_s_N", colors::slave, p.s_m, p.alpha_f_slave_F_N},
                             {"F_m", "F_m_N", colors::master, p.s_m, p.master_F_N, true}};
  Plot& forces = session_.forces_plot();
  UiProbe& probe = host_.probe();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w = std::floor((size.x - 2 * gap) / 3);
  plot_path_height_.draw("##path height", {w, size.y});
  probe.rect("plot_path_height", plot_path_height_.rect());
  ImGui::SameLine();
  plot_path_force_.draw("##path force", {w, size.y});
  probe.rect("plot_path_force", plot_path_force_.rect());
  ImGui::SameLine();
  forces.draw("##forces", {size.x - 2 * w - 2 * gap, size.y});
  probe.rect("plot_forces", forces.rect());
  for (Plot* q : {&plot_path_height_, &plot_path_force_, &forces}) host_.export_plot(*q);
}

std::optional<std::string> TactileMode::action(const std::string& name, const std::vector<std::string>& args) {
  if (name == "path") {
    // Fractions of the map: x0 y0 x1 y1 [x2 y2 ...].
    const core::HeightMap& m = host_.views().map_info();
    path_m_.clear();
    for (std::size_t i = 0; i + 1 < args.size(); i += 2)
      path_m_.emplace_back(m.xoff_m + action_number(args, i) * m.xreal_m, m.yoff_m + action_number(args, i + 1) * m.yreal_m);
    return "";
  }
  if (name == "follow") {
    if (path_m_.size() < 2 || !session_.live()) return "no path to follow (draw one, or `do path ...`)";
    if (!args.empty()) session_.path_speed_m_per_s() = action_number(args, 0);
    session_.follow(path_m_);
    return "";
  }
  return std::nullopt;
}

}  // namespace telenano::app::gui
