#include "render/units.hpp"

#include <cmath>
#include <cstdio>

namespace telenano::render {

std::string format_si(double value, const std::string& unit, int digits) {
  struct Prefix {
    double scale;
    const char* symbol;
  };
  static const Prefix prefixes[] = {{1e9, "G"},  {1e6, "M"},       {1e3, "k"},   {1, ""},     {1e-3, "m"},
                                    {1e-6, "µ"}, {1e-9, "n"},      {1e-12, "p"}, {1e-15, "f"}};
  if (!std::isfinite(value)) return "? " + unit;
  const double a = std::abs(value);
  const Prefix* p = &prefixes[3];
  if (a > 0) {
    p = &prefixes[std::size(prefixes) - 1];
    // Leave room for rounding (999.96 nm -> "1 µm").
    for (const Prefix& q : prefixes)
      if (a >= q.scale * (1 - 0.5 * std::pow(10.0, -digits))) {
        p = &q;
        break;
      }
  }
  double scaled = value / p->scale;
  const int int_digits = std::abs(scaled) >= 1 ? int(std::floor(std::log10(std::abs(scaled)))) + 1 : 1;
  const int decimals = std::max(0, digits - int_digits);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, scaled);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s + " " + p->symbol + unit;
}

ScaleBar choose_scale_bar(double max_length_m) {
  ScaleBar bar;
  if (!(max_length_m > 0) || !std::isfinite(max_length_m)) return bar;
  const double decade = std::pow(10.0, std::floor(std::log10(max_length_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= max_length_m * (1 + 1e-9)) {
      bar.length_m = m * decade;
      break;
    }
  if (bar.length_m == 0) bar.length_m = decade;
  bar.label = format_si(bar.length_m, "m");
  return bar;
}

double nice_step(double span, int ticks) {
  if (!(span > 0) || ticks < 1) return 1;
  const double raw = span / ticks;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw) return m * decade;
  return 10 * decade;
}

}  // namespace telenano::render
