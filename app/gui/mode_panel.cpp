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

}  // namespace telenano::app::gui
