#include "physics/core/si_format.hpp"

#include <cmath>
#include <cstdio>

namespace telenano::core {

namespace {

struct Prefix {
  double scale;
  const char* symbol;
};
const Prefix kPrefixes[] = {{1e9, "G"},  {1e6, "M"},  {1e3, "k"},   {1, ""},     {1e-3, "m"},
                            {1e-6, "µ"}, {1e-9, "n"}, {1e-12, "p"}, {1e-15, "f"}};

const Prefix& prefix_for(double magnitude, int digits) {
  if (!(magnitude > 0)) return kPrefixes[3];
  // Leave room for rounding (999.96 nm -> "1 µm").
  for (const Prefix& q : kPrefixes)
    if (magnitude >= q.scale * (1 - 0.5 * std::pow(10.0, -digits))) return q;
  return kPrefixes[std::size(kPrefixes) - 1];
}

std::string format_with(double value, const Prefix& p, const std::string& unit, int digits) {
  const double scaled = value / p.scale;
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
  return s + " " + p.symbol + unit;
}

}  // namespace

std::string format_si(double value, const std::string& unit, int digits) {
  if (!std::isfinite(value)) return "? " + unit;
  return format_with(value, prefix_for(std::abs(value), digits), unit, digits);
}

std::string format_si_like(double value, double reference, const std::string& unit, int digits) {
  if (!std::isfinite(value)) return "? " + unit;
  return format_with(value, prefix_for(std::abs(reference), digits), unit, digits);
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

}  // namespace telenano::core
