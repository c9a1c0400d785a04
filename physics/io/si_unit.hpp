// SI unit strings as AFM files spell them ("µm", "nm", "pA", "V", "deg"):
// split into a power-of-ten prefix and the base unit, so that readers can
// convert values to SI base units at import (DESIGN.md, "Units").
#pragma once

#include <string>
#include <string_view>

namespace telenano::io {

struct SiUnit {
  std::string base;  // "m", "A", "V", "N", "deg", ... ("" = dimensionless)
  int power10 = 0;   // value_in_base = value · 10^power10
};

// "nm" -> {m, -9}; "µm" (UTF-8 µ, Greek mu, Latin-1 0xB5 or 'u') -> {m, -6};
// "Å" -> {m, -10}; "m" -> {m, 0}; "mV" -> {V, -3}. A prefix is taken only
// when what follows it is a known base unit, so "Pa", "min", "cd" stay whole;
// anything else (compound units like "N/m") is kept as it is, power 0.
// The base comes back as valid UTF-8 on one line (control bytes -> space),
// trimmed, so that every writer can store it as it is.
SiUnit parse_si_unit(std::string_view text);

// 10^p for |p| <= 30, exact for the prefixes used (a power table).
double pow10_int(int p);

// The text as valid UTF-8: returned as is when it already is, otherwise read
// as Latin-1 (old Gwyddion files store "µm" as the single byte 0xB5).
std::string to_valid_utf8(std::string_view text);

// One-line text for headers: CR, LF, NUL and other control bytes -> space.
std::string one_line(std::string_view text);

}  // namespace telenano::io
