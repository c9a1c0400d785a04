// Bytes from files made safe to print on one line (physics/core/utf8).
#include <gtest/gtest.h>

#include "physics/core/utf8.hpp"

using namespace telenano;

TEST(Utf8, PrintableEscapesWhatATerminalWouldActOn) {
  // The crashers' type names: a newline splits a one-line error, ESC [ 2 J clears the screen.
  EXPECT_EQ(core::printable("GwyContain\nr"), "GwyContain\\nr");
  EXPECT_EQ(core::printable("Gwy\x1b[2JContainer"), "Gwy\\x1b[2JContainer");
  EXPECT_EQ(core::printable("tab\tcr\rdel\x7f"), "tab\\tcr\\rdel\\x7f");
  EXPECT_EQ(core::printable("\xC2\x9B" "31m"), "\\u{009b}31m");       // C1 CSI
  EXPECT_EQ(core::printable("evil\xE2\x80\xAEtxt"), "evil\\u{202e}txt");  // right-to-left override
  EXPECT_EQ(core::printable("caf\xE9"), "caf\\xe9");                    // Latin-1 byte, not UTF-8
  EXPECT_EQ(core::printable("2 \xC2\xB5m, 1 \xC3\x85"), "2 \xC2\xB5m, 1 \xC3\x85");  // µ and Å stay
  EXPECT_EQ(core::printable(core::printable("a\nb")), "a\\nb");         // idempotent
}

TEST(Utf8, ValidityFollowsRfc3629) {
  std::size_t bad = 0;
  EXPECT_TRUE(core::is_valid_utf8("plain \xE2\x82\xAC \xF0\x9F\x98\x80"));
  EXPECT_FALSE(core::is_valid_utf8("ab\xC0\xAF", &bad));  // overlong
  EXPECT_EQ(bad, 2u);
  EXPECT_FALSE(core::is_valid_utf8("\xED\xA0\x80"));   // surrogate
  EXPECT_FALSE(core::is_valid_utf8("\xF4\x90\x80\x80"));  // beyond U+10FFFF
  EXPECT_FALSE(core::is_valid_utf8("\xE2\x82"));        // cut short
}
