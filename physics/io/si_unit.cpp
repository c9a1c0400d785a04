#include "physics/io/si_unit.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "physics/core/utf8.hpp"

namespace telenano::io {

namespace {

// Base units a prefix may stand before (Gwyddion's and the SI's usual ones).
constexpr std::array<std::string_view, 20> kBaseUnits = {"m", "s", "A", "V", "N", "W", "J", "Pa", "Hz", "C",
                                                         "F", "K", "g", "Ohm", "Ω", "S", "T", "rad", "eV", "H"};

bool is_base_unit(std::string_view u) {
  for (auto b : kBaseUnits)
    if (u == b) return true;
  return false;
}

struct Prefix {
  std::string_view text;
  int power10;
};
// Longest spellings first so that "da" would win over "d" (not used: deca is absent).
constexpr std::array<Prefix, 18> kPrefixes = {{{"\xC2\xB5", -6},  // MICRO SIGN (UTF-8)
                                               {"\xCE\xBC", -6},  // GREEK SMALL LETTER MU
                                               {"u", -6},
                                               {"y", -24},
                                               {"z", -21},
                                               {"a", -18},
                                               {"f", -15},
                                               {"p", -12},
                                               {"n", -9},
                                               {"m", -3},
                                               {"c", -2},
                                               {"d", -1},
                                               {"k", 3},
                                               {"M", 6},
                                               {"G", 9},
                                               {"T", 12},
                                               {"P", 15},
                                               {"E", 18}}};

}  // namespace

double pow10_int(int p) {
  static const auto table = [] {
    std::array<double, 61> t{};
    for (int i = -30; i <= 30; ++i) t[std::size_t(i + 30)] = std::stod("1e" + std::to_string(i));
    return t;
  }();
  if (p < -30 || p > 30) return std::pow(10.0, p);
  return table[std::size_t(p + 30)];
}

SiUnit parse_si_unit(std::string_view raw) {
  // Valid UTF-8 on one line, without surrounding blanks.
  const std::string text = one_line(to_valid_utf8(raw));
  std::string_view u = text;
  while (!u.empty() && u.front() == ' ') u.remove_prefix(1);
  while (!u.empty() && u.back() == ' ') u.remove_suffix(1);
  if (u.empty() || is_base_unit(u)) return {std::string(u), 0};
  // Ångström: the letter (U+00C5), the ANGSTROM SIGN (U+212B) or "A" spelled out.
  if (u == "\xC3\x85" || u == "\xE2\x84\xAB" || u == "Angstrom" || u == "angstrom") return {"m", -10};
  for (const auto& prefix : kPrefixes) {
    if (u.size() > prefix.text.size() && u.substr(0, prefix.text.size()) == prefix.text &&
        is_base_unit(u.substr(prefix.text.size())))
      return {std::string(u.substr(prefix.text.size())), prefix.power10};
  }
  return {std::string(u), 0};
}

std::string to_valid_utf8(std::string_view text) {
  if (core::is_valid_utf8(text)) return std::string(text);
  std::string out;
  out.reserve(text.size() * 2);
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += char(0xC0 | (c >> 6));
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& ch : out)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F) ch = ' ';
  return out;
}

}  // namespace telenano::io
