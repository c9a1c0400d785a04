// SI unit strings with prefixes, as AFM files spell them.
#include <gtest/gtest.h>

#include "physics/io/si_unit.hpp"

using telenano::io::parse_si_unit;

TEST(SiUnit, SplitsKnownPrefixesFromBaseUnits) {
  struct Case {
    const char* text;
    const char* base;
    int power10;
  };
  const Case cases[] = {
      {"m", "m", 0},          {"nm", "m", -9},       {"\xC2\xB5m", "m", -6}, {"\xCE\xBCm", "m", -6},
      {"um", "m", -6},        {"\xB5m", "m", -6},    {"pA", "A", -12},       {"mV", "V", -3},
      {"kHz", "Hz", 3},       {"Pa", "Pa", 0},       {"MPa", "Pa", 6},       {"\xC3\x85", "m", -10},
      {" nm ", "m", -9},      {"", "", 0},           {"deg", "deg", 0},      {"N/m", "N/m", 0},
      {"min", "min", 0},      {"mm", "m", -3},       {"nN", "N", -9},        {"\xC2\xB5", "\xC2\xB5", 0},
  };
  for (const auto& c : cases) {
    const auto u = parse_si_unit(c.text);
    EXPECT_EQ(u.base, c.base) << "unit '" << c.text << "'";
    EXPECT_EQ(u.power10, c.power10) << "unit '" << c.text << "'";
  }
}

TEST(SiUnit, Pow10IsExactForPrefixPowers) {
  EXPECT_EQ(telenano::io::pow10_int(-9), 1e-9);
  EXPECT_EQ(telenano::io::pow10_int(-6), 1e-6);
  EXPECT_EQ(telenano::io::pow10_int(0), 1.0);
  EXPECT_EQ(telenano::io::pow10_int(12), 1e12);
}

TEST(SiUnit, Latin1BecomesUtf8AndValidUtf8StaysAsIs) {
  EXPECT_EQ(telenano::io::to_valid_utf8("\xB5m"), "\xC2\xB5m");
  EXPECT_EQ(telenano::io::to_valid_utf8("\xC2\xB5m"), "\xC2\xB5m");
  EXPECT_EQ(telenano::io::to_valid_utf8("plain"), "plain");
  // An overlong encoding of '/' is not valid UTF-8: read as Latin-1.
  EXPECT_EQ(telenano::io::to_valid_utf8("\xC0\xAF"), "\xC3\x80\xC2\xAF");
  EXPECT_EQ(telenano::io::one_line("a\nb\rc"), "a b c");
}
