// The app's look: a dark, low-glare theme for a microscope room, DejaVu
// fonts with the Greek letters and symbols the labels use (α, Δ, µ, ², ·),
// and the colours every panel shares (master red, slave blue, ...).
#pragma once

#include <imgui.h>

#include <string>

namespace telenano::app::gui {

struct Fonts {
  ImFont* regular = nullptr;  // UI text
  ImFont* large = nullptr;    // big readouts (force gauge, banner)
  ImFont* mono = nullptr;     // numbers that change every frame
  std::string problem;        // why the TrueType fonts are missing ("" when loaded)
};

// Adds the fonts to the current context's atlas (call before the backend
// builds it). Falls back to ImGui's built-in font when DejaVu is missing.
Fonts load_fonts(float scale = 1.f);
void apply_style();

// Shared colours.
namespace colors {
inline constexpr ImU32 master = IM_COL32(236, 96, 72, 255);     // x_m, F_m
inline constexpr ImU32 slave = IM_COL32(80, 160, 240, 255);     // x_s, F_s
inline constexpr ImU32 surface = IM_COL32(110, 200, 120, 255);  // sample height
inline constexpr ImU32 contact = IM_COL32(250, 176, 50, 255);   // contact events
inline constexpr ImU32 extra = IM_COL32(190, 140, 240, 255);
inline constexpr ImU32 ok = IM_COL32(110, 200, 120, 255);
inline constexpr ImU32 warn = IM_COL32(250, 176, 50, 255);
inline constexpr ImU32 fault = IM_COL32(235, 70, 60, 255);
inline constexpr ImU32 fault_banner = IM_COL32(150, 32, 28, 255);
inline constexpr ImU32 panel_label = IM_COL32(160, 170, 185, 255);
}  // namespace colors

}  // namespace telenano::app::gui
