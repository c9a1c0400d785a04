// Colour maps for heights: gray, a Gwyddion-like gold, and a perceptually
// uniform map computed here (linear lightness in CIELAB, viridis-like hues).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace telenano::render {

enum class Colormap { gray, gold, uniform };

// "gray" | "gold" | "uniform" (telenano::InputError listing them otherwise).
Colormap parse_colormap(const std::string& name);
std::string colormap_name(Colormap map);
std::vector<std::string> colormap_names();

using Rgb8 = std::array<std::uint8_t, 3>;
// 256 sRGB entries from ẑ = 0 to 1.
const std::array<Rgb8, 256>& colormap_table(Colormap map);
// The entry for ẑ ∈ [0,1] (nearest of 256).
Rgb8 colormap_lookup(Colormap map, double z_hat);

}  // namespace telenano::render
