#include "app/gui/mode_panel.hpp"

#include <imgui.h>

namespace telenano::app::gui {

void mode_heading(const Fonts& fonts, const char* title, const char* section, const char* what_to_do) {
  ImGui::PushFont(fonts.large);
  ImGui::TextUnformatted(title);
  ImGui::PopFont();
  ImGui::TextDisabled("%s", section);
  ImGui::PushTextWrapPos(0);
  ImGui::TextUnformatted(what_to_do);
  ImGui::PopTextWrapPos();
}

MasterView latest_master_view(const SignalHistory& history, const TrainingSetup* setup) {
  MasterView v;
  if (!history.t.empty()) {
    const std::size_t i = history.size() - 1;
    v.x_m_m = history.x_m[i];
    v.F_m_N = history.F_m[i];
    v.alpha_f_F_s_N = history.alpha_f_F_s[i];
    v.contact = history.contact[i] != 0;
  }
  if (setup) v.travel_m = 0.5 * (setup->config.master.max_position_m - setup->config.master.min_position_m);
  return v;
}

}  // namespace telenano::app::gui
