#include "app/gui/master_widget.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

#include "app/gui/style.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {
// A scale that grows at once and shrinks slowly, in 1-2-5 steps.
double follow_scale(double current, double needed, double floor_value) {
  double target = std::max(needed * 1.25, floor_value);
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= target) {
      target = m * decade;
      break;
    }
  if (target > current) return target;
  return needed * 1.25 < 0.2 * current ? target : current;
}
}  // namespace

void MasterWidget::draw(const MasterView& v, ImVec2 size, bool keys, ImFont* large_font) {
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  rect_ = {p0.x, p0.y, p0.x + size.x, p0.y + size.y};

  // Input: drag (relative force), wheel (held force), keys.
  ImGui::InvisibleButton("##master", size);
  const bool hovered = ImGui::IsItemHovered();
  if (ImGui::IsItemActive()) {
    dragging_ = true;
    const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.f);
    drag_N_ = std::clamp(double(d.y) * newton_per_px, -max_force_N, max_force_N);
  } else {
    dragging_ = false;
    drag_N_ = 0;
  }
  if (hovered && io.MouseWheel != 0) held_N_ -= wheel_step_N * double(io.MouseWheel);
  if (keys) {
    const double dt = std::min<double>(io.DeltaTime, 0.1);
    if (ImGui::IsKeyDown(GLFW_KEY_DOWN) || ImGui::IsKeyDown(GLFW_KEY_S)) held_N_ += key_rate_N_per_s * dt;
    if (ImGui::IsKeyDown(GLFW_KEY_UP) || ImGui::IsKeyDown(GLFW_KEY_W)) held_N_ -= key_rate_N_per_s * dt;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) held_N_ = 0;
  }
  held_N_ = std::clamp(held_N_, -max_force_N, max_force_N);

  // Layout: the track on the left 55 %, the gauge on the right.
  const float pad = 8, label_h = ImGui::GetTextLineHeight();
  const float track_w = std::floor(size.x * 0.55f);
  const ImVec2 t0{p0.x + pad, p0.y + label_h + 10}, t1{p0.x + track_w - pad, p0.y + size.y - 2 * label_h - 14};
  const ImVec2 g0{p0.x + track_w + pad, t0.y}, g1{p0.x + size.x - pad, t1.y};
  gauge_rect_ = {g0.x, g0.y, g1.x, g1.y};
  dl->AddRectFilled({rect_.x, rect_.y}, {rect_.z, rect_.w}, ImGui::GetColorU32(ImGuiCol_ChildBg), 4);
  if (hovered || dragging_) dl->AddRect({rect_.x, rect_.y}, {rect_.z, rect_.w}, IM_COL32(80, 170, 190, 160), 4);
  const ImU32 dim = ImGui::GetColorU32(ImGuiCol_TextDisabled), text = ImGui::GetColorU32(ImGuiCol_Text);
  dl->AddText({t0.x, p0.y + 4}, dim, "master arm");
  dl->AddText({g0.x, p0.y + 4}, dim, "force");

  // [track] positions: 0 (teleoperation start) near the top, the sample below.
  view_half_range_m_ = follow_scale(view_half_range_m_, std::max(std::abs(v.position_m), std::abs(v.cursor_m)), 0.2e-3);
  const double range = std::min(view_half_range_m_, v.travel_m);
  const float track_h = t1.y - t0.y;
  const float y_zero = t0.y + 0.2f * track_h;
  const auto y_of = [&](double x) { return float(y_zero + x / range * 0.75 * track_h); };
  const float cx = (t0.x + t1.x) / 2;
  dl->AddRectFilled({cx - 3, t0.y}, {cx + 3, t1.y}, IM_COL32(55, 60, 68, 255), 3);
  for (int i = -1; i <= 4; ++i) {
    const double x = range * 0.25 * i;
    const float y = y_of(x);
    if (y < t0.y || y > t1.y) continue;
    dl->AddLine({cx - 10, y}, {cx + 10, y}, IM_COL32(255, 255, 255, 40));
    if (i % 2 == 0) {
      const std::string l = core::format_si_like(x, range, "m", 2);
      dl->AddText({t0.x, y - label_h / 2}, dim, l.c_str());
    }
  }
  // The arm (a block), the finger (a pad) and the spring between.
  const float arm_y = std::clamp(y_of(v.position_m), t0.y, t1.y);
  const float finger_y = std::clamp(y_of(v.cursor_m), t0.y, t1.y);
  const float spring_x = cx + 26;
  const int coils = 7;
  ImVec2 prev{spring_x, finger_y};
  for (int i = 1; i <= 2 * coils; ++i) {
    const float u = float(i) / float(2 * coils);
    const ImVec2 p{spring_x + ((i % 2) ? 6.f : -6.f) * (i == 2 * coils ? 0.f : 1.f), finger_y + u * (arm_y - finger_y)};
    dl->AddLine(prev, p, IM_COL32(200, 200, 200, 200), 1.5f);
    prev = p;
  }
  dl->AddRectFilled({cx - 22, arm_y - 7}, {cx + 22, arm_y + 7}, v.contact ? colors::contact : IM_COL32(170, 180, 195, 255), 3);
  dl->AddLine({cx + 22, arm_y}, {spring_x, arm_y}, IM_COL32(200, 200, 200, 200), 1.5f);
  dl->AddCircleFilled({spring_x, finger_y}, 7, colors::master);
  dl->AddText({t0.x, t1.y + 4}, text, ("x_m " + core::format_si(v.position_m, "m", 3)).c_str());

  // [gauge] F_m and alpha_f F_s on one scale, push (positive) downward.
  gauge_range_N_ = follow_scale(gauge_range_N_, std::max(std::abs(v.operator_force_N), std::abs(v.alpha_f_slave_F_N)), 0.5);
  const float gh = g1.y - g0.y, gy0 = g0.y + 0.5f * gh;
  const float gw = (g1.x - g0.x) / 2 - 3;
  const auto gy = [&](double F) { return float(gy0 + std::clamp(F / gauge_range_N_, -1.0, 1.0) * 0.5 * gh); };
  dl->AddRectFilled(g0, g1, IM_COL32(22, 24, 28, 255), 3);
  dl->AddLine({g0.x, gy0}, {g1.x, gy0}, IM_COL32(255, 255, 255, 70));
  dl->AddRectFilled({g0.x + 2, std::min(gy0, gy(v.operator_force_N))}, {g0.x + 2 + gw, std::max(gy0, gy(v.operator_force_N))}, colors::master, 2);
  dl->AddRectFilled({g1.x - 2 - gw, std::min(gy0, gy(v.alpha_f_slave_F_N))}, {g1.x - 2, std::max(gy0, gy(v.alpha_f_slave_F_N))},
                    colors::slave, 2);
  const std::string top = core::format_si(-gauge_range_N_, "N", 2), bottom = core::format_si(gauge_range_N_, "N", 2);
  dl->AddText({g0.x + 2, g0.y + 1}, dim, top.c_str());
  dl->AddText({g0.x + 2, g1.y - label_h - 1}, dim, bottom.c_str());
  // Numbers under both.
  ImGui::PushFont(large_font);
  const std::string big = core::format_si(v.operator_force_N, "N", 3);
  dl->AddText(large_font, large_font->FontSize, {g0.x, t1.y + 2}, colors::master, big.c_str());
  ImGui::PopFont();
  const std::string fs = "α_f·F_s " + core::format_si(v.alpha_f_slave_F_N, "N", 3);
  dl->AddText({g0.x, t1.y + 6 + large_font->FontSize}, colors::slave, fs.c_str());
  const std::string finger = "finger " + core::format_si(finger_force_N(), "N", 2);
  dl->AddText({t0.x, t1.y + 6 + large_font->FontSize}, colors::master, finger.c_str());
}

}  // namespace telenano::app::gui
