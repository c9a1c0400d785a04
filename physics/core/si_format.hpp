// SI labels for the views: scale-bar lengths and axis values with the prefix
// chosen from the value (nm below 1 µm, µm below 1 mm, ...), the way
// Gwyddion formats them at the edge of the display.
#pragma once

#include <string>

namespace telenano::core {

// "250 nm", "1.5 µm", "-3 pV"; `unit` is the SI unit symbol ("m", "V").
// Up to `digits` significant digits, trailing zeros dropped.
std::string format_si(double value, const std::string& unit, int digits = 3);
// The same with the prefix that suits `reference` (so that the ends of a
// range or the ticks of an axis share one prefix: "0 µm" ... "2 µm").
std::string format_si_like(double value, double reference, const std::string& unit, int digits = 3);

// A scale bar no longer than `max_length_m`: 1, 2 or 5 times a power of ten.
struct ScaleBar {
  double length_m = 0;
  std::string label;
};
ScaleBar choose_scale_bar(double max_length_m);

// A "nice" tick step (1, 2, 5 x 10^k) giving about `ticks` intervals over `span`.
double nice_step(double span, int ticks);

}  // namespace telenano::core
