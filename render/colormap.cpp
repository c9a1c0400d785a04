#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint8_t to_byte(double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

std::array<Rgb8, 256> make_gray() {
  std::array<Rgb8, 256> t{};
  for (int i = 0; i < 256; ++i) t[std::size_t(i)] = {std::uint8_t(i), std::uint8_t(i), std::uint8_t(i)};
  return t;
}

// Near black - brown - gold - pale yellow, in the spirit of Gwyddion's "Gold";
// piecewise linear between our own key colours (sRGB).
std::array<Rgb8, 256> make_gold() {
  struct Key {
    double t, r, g, b;
  };
  const Key keys[] = {{0.00, 0.07, 0.035, 0.01}, {0.30, 0.45, 0.22, 0.03}, {0.60, 0.85, 0.58, 0.16},
                      {0.85, 0.99, 0.86, 0.45}, {1.00, 1.00, 1.00, 0.92}};
  std::array<Rgb8, 256> t{};
  for (int i = 0; i < 256; ++i) {
    const double x = i / 255.0;
    std::size_t k = 0;
    while (k + 2 < std::size(keys) && x > keys[k + 1].t) ++k;
    const Key &a = keys[k], &b = keys[k + 1];
    const double f = (x - a.t) / (b.t - a.t);
    t[std::size_t(i)] = {to_byte(a.r + f * (b.r - a.r)), to_byte(a.g + f * (b.g - a.g)), to_byte(a.b + f * (b.b - a.b))};
  }
  return t;
}

// CIELAB (D65) to linear sRGB.
std::array<double, 3> lab_to_linear_rgb(double L, double a, double b) {
  const double fy = (L + 16) / 116, fx = fy + a / 500, fz = fy - b / 200;
  const auto finv = [](double f) { return f > 6.0 / 29 ? f * f * f : 3 * (6.0 / 29) * (6.0 / 29) * (f - 4.0 / 29); };
  const double X = 0.95047 * finv(fx), Y = finv(fy), Z = 1.08883 * finv(fz);
  return {3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
          0.0557 * X - 0.2040 * Y + 1.0570 * Z};
}

double srgb_gamma(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }

// A perceptually uniform map designed here: lightness L* rises linearly from
// 16 to 92 (so equal steps in ẑ are equal steps in lightness, and the map
// reads in gray too) while the hue turns from violet (290°) through blue and
// teal to yellow (100°), like viridis. Chroma follows a quadratic Bézier
// (40, 30, 75) and is cut back where sRGB cannot show it. With these
// control values the CIE76 colour difference between neighbouring entries
// varies by less than a factor 2.5 along the map (tests/render/test_units).
std::array<Rgb8, 256> make_uniform() {
  std::array<Rgb8, 256> t{};
  for (int i = 0; i < 256; ++i) {
    const double s = i / 255.0;
    const double L = 16 + 76 * s;
    const double hue = (290 - 190 * s) * kPi / 180;
    double C = 40 * (1 - s) * (1 - s) + 2 * 30 * s * (1 - s) + 75 * s * s;
    std::array<double, 3> rgb{};
    // Largest chroma (in steps of 0.25) inside the sRGB gamut.
    for (; C > 0; C -= 0.25) {
      rgb = lab_to_linear_rgb(L, C * std::cos(hue), C * std::sin(hue));
      if (std::all_of(rgb.begin(), rgb.end(), [](double v) { return v >= 0 && v <= 1; })) break;
    }
    if (C <= 0) rgb = lab_to_linear_rgb(L, 0, 0);
    t[std::size_t(i)] = {to_byte(srgb_gamma(rgb[0])), to_byte(srgb_gamma(rgb[1])), to_byte(srgb_gamma(rgb[2]))};
  }
  return t;
}

}  // namespace

Colormap parse_colormap(const std::string& name) {
  if (name == "gray" || name == "grey") return Colormap::gray;
  if (name == "gold") return Colormap::gold;
  if (name == "uniform") return Colormap::uniform;
  throw InputError("unknown colour map '" + name + "' (expected gray, gold or uniform)");
}

std::string colormap_name(Colormap map) {
  switch (map) {
    case Colormap::gray: return "gray";
    case Colormap::gold: return "gold";
    case Colormap::uniform: return "uniform";
  }
  return "gray";
}

std::vector<std::string> colormap_names() { return {"gray", "gold", "uniform"}; }

const std::array<Rgb8, 256>& colormap_table(Colormap map) {
  static const std::array<Rgb8, 256> gray = make_gray(), gold = make_gold(), uniform = make_uniform();
  switch (map) {
    case Colormap::gold: return gold;
    case Colormap::uniform: return uniform;
    case Colormap::gray: break;
  }
  return gray;
}

Rgb8 colormap_lookup(Colormap map, double z_hat) {
  const double z = std::isfinite(z_hat) ? std::clamp(z_hat, 0.0, 1.0) : 0.0;
  return colormap_table(map)[std::size_t(std::lround(z * 255.0))];
}

}  // namespace telenano::render
