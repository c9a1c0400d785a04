#include "app/gui/style.hpp"

#include <cstdlib>
#include <filesystem>

namespace telenano::app::gui {

namespace {

const ImWchar* glyph_ranges() {
  // Latin-1, Greek (α, Δ), general punctuation (– — • …), super/subscripts,
  // arrows, the minus sign and ≤ ≥.
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027, 0x2070, 0x209F,
                                   0x2190, 0x21FF, 0x2212, 0x2212, 0x2264, 0x2265, 0x25A0, 0x25CF, 0};
  return ranges;
}

std::string font_file(const char* name) {
  const char* dirs[] = {"/usr/share/fonts/truetype/dejavu/"};
  for (const char* d : dirs) {
    const std::string p = std::string(d) + name;
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

}  // namespace

Fonts load_fonts(float scale) {
  Fonts f;
  ImGuiIO& io = ImGui::GetIO();
  const std::string sans = font_file("DejaVuSans.ttf"), mono = font_file("DejaVuSansMono.ttf");
  ImFontConfig config;
  config.OversampleH = 2;
  config.OversampleV = 1;
  if (!sans.empty()) {
    f.regular = io.Fonts->AddFontFromFileTTF(sans.c_str(), 15.f * scale, &config, glyph_ranges());
    f.large = io.Fonts->AddFontFromFileTTF(sans.c_str(), 21.f * scale, &config, glyph_ranges());
  }
  if (!mono.empty()) f.mono = io.Fonts->AddFontFromFileTTF(mono.c_str(), 14.f * scale, &config, glyph_ranges());
  if (!f.regular) {
    f.problem = "DejaVu Sans not found (Debian package fonts-dejavu-core): using ImGui's built-in font";
    f.regular = io.Fonts->AddFontDefault();
  }
  if (!f.large) f.large = f.regular;
  if (!f.mono) f.mono = f.regular;
  io.FontDefault = f.regular;
  return f;
}

void apply_style() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 3;
  s.ChildRounding = 3;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.PopupRounding = 3;
  s.TabRounding = 3;
  s.WindowBorderSize = 1;
  s.FrameBorderSize = 0;
  s.WindowPadding = {8, 8};
  s.FramePadding = {7, 4};
  s.ItemSpacing = {8, 5};
  s.ItemInnerSpacing = {6, 4};
  s.ScrollbarSize = 12;
  s.WindowTitleAlign = {0.0f, 0.5f};
  ImVec4* c = s.Colors;
  const ImVec4 bg{0.105f, 0.115f, 0.13f, 1.f}, panel{0.135f, 0.148f, 0.168f, 1.f};
  const ImVec4 accent{0.20f, 0.55f, 0.62f, 1.f}, accent_hi{0.26f, 0.66f, 0.74f, 1.f};
  c[ImGuiCol_WindowBg] = panel;
  c[ImGuiCol_ChildBg] = {0.115f, 0.126f, 0.143f, 1.f};
  c[ImGuiCol_PopupBg] = {0.12f, 0.13f, 0.15f, 0.98f};
  c[ImGuiCol_MenuBarBg] = bg;
  c[ImGuiCol_Border] = {0.25f, 0.27f, 0.30f, 0.8f};
  c[ImGuiCol_TitleBg] = bg;
  c[ImGuiCol_TitleBgActive] = {0.14f, 0.19f, 0.22f, 1.f};
  c[ImGuiCol_FrameBg] = {0.19f, 0.21f, 0.24f, 1.f};
  c[ImGuiCol_FrameBgHovered] = {0.23f, 0.26f, 0.30f, 1.f};
  c[ImGuiCol_FrameBgActive] = {0.26f, 0.30f, 0.35f, 1.f};
  c[ImGuiCol_Button] = {0.21f, 0.24f, 0.28f, 1.f};
  c[ImGuiCol_ButtonHovered] = accent;
  c[ImGuiCol_ButtonActive] = accent_hi;
  c[ImGuiCol_Header] = {0.20f, 0.30f, 0.34f, 1.f};
  c[ImGuiCol_HeaderHovered] = accent;
  c[ImGuiCol_HeaderActive] = accent_hi;
  c[ImGuiCol_Tab] = {0.17f, 0.19f, 0.22f, 1.f};
  c[ImGuiCol_TabHovered] = accent;
  c[ImGuiCol_TabActive] = {0.18f, 0.42f, 0.48f, 1.f};
  c[ImGuiCol_CheckMark] = accent_hi;
  c[ImGuiCol_SliderGrab] = accent;
  c[ImGuiCol_SliderGrabActive] = accent_hi;
  c[ImGuiCol_Separator] = {0.25f, 0.27f, 0.30f, 1.f};
  c[ImGuiCol_Text] = {0.90f, 0.92f, 0.94f, 1.f};
  c[ImGuiCol_TextDisabled] = {0.55f, 0.59f, 0.64f, 1.f};
}

}  // namespace telenano::app::gui
