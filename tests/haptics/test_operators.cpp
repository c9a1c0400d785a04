// Scripted and spring operators for the virtual device.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "haptics/devices/operators.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(Operators, PressHoldReleaseShape) {
  BuiltinProfile p;  // start 0.8 s, rise 0.5 s, hold 3 s, fall 0.3 s, peak 1 N
  p.peak_N = 2.0;
  ScriptedOperator op(p);
  EXPECT_EQ(op.force_at(0.5), 0.0);
  EXPECT_NEAR(op.force_at(0.8 + 0.25), 1.0, 1e-12);  // half way up the half-cosine
  EXPECT_EQ(op.force_at(2.0), 2.0);
  EXPECT_NEAR(op.force_at(0.8 + 3.5 + 0.15), 1.0, 1e-12);
  EXPECT_EQ(op.force_at(10.0), 0.0);
  EXPECT_NEAR(op.end_s(), 4.6, 1e-12);  // the release of Fig. 6.18 at ~4.6 s
}

TEST(Operators, RampAndSine) {
  ScriptedOperator ramp(parse_builtin_profile("ramp,peak_N=3,start_s=1,rise_s=2", {}));
  EXPECT_EQ(ramp.force_at(0.9), 0.0);
  EXPECT_NEAR(ramp.force_at(2.0), 1.5, 1e-12);
  EXPECT_EQ(ramp.force_at(9.0), 3.0);
  ScriptedOperator sine(parse_builtin_profile("sine,peak_N=2,start_s=0,period_s=4,offset_N=0.5", {}));
  EXPECT_NEAR(sine.force_at(1.0), 2.5, 1e-12);
  EXPECT_NEAR(sine.force_at(3.0), -1.5, 1e-12);
}

TEST(Operators, BuiltinParsingRejectsBadInput) {
  EXPECT_THROW(parse_builtin_profile("wiggle", {}), InputError);
  EXPECT_THROW(parse_builtin_profile("sine,peak=2", {}), InputError);
  EXPECT_THROW(parse_builtin_profile("sine,period_s=abc", {}), InputError);
  EXPECT_THROW(parse_builtin_profile("sine,period_s=0", {}), InputError);
  EXPECT_THROW(parse_builtin_profile("ramp,peak_N=1e9", {}), InputError);
}

TEST(Operators, CsvScriptInterpolatesAndHolds) {
  const auto path = write_temp("op_ok.csv", "t_s,F_N\n0,0\n1,2\n# comment\n3,-2\n");
  ScriptedOperator op = read_operator_csv(path);
  EXPECT_EQ(op.force_at(-1), 0.0);
  EXPECT_NEAR(op.force_at(0.5), 1.0, 1e-12);
  EXPECT_NEAR(op.force_at(2.0), 0.0, 1e-12);
  EXPECT_NEAR(op.force_at(0.25), 0.5, 1e-12);  // going back in time still works
  EXPECT_EQ(op.force_at(5), -2.0);
  EXPECT_EQ(op.end_s(), 3.0);
}

TEST(Operators, CsvErrorsNameFileAndOffset) {
  struct Case {
    const char* text;
    std::size_t offset;
  } cases[] = {
      {"time,force\n0,1\n", 0},         // wrong header
      {"t_s,F_N\n0,1\n1,x\n", 12},      // not a number, on the 3rd line
      {"t_s,F_N\n0,1\n0,2\n", 12},      // time not increasing
      {"t_s,F_N\n0,1\n1,nan\n", 12},    // not finite
      {"t_s,F_N\n", 8},                 // no samples
      {"", 0},                          // empty
  };
  for (const auto& c : cases) {
    const auto path = write_temp("op_bad.csv", c.text);
    try {
      read_operator_csv(path);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const FileError& e) {
      EXPECT_EQ(e.byte_offset(), c.offset) << c.text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("op_bad.csv"), std::string::npos);
    }
  }
  EXPECT_THROW(read_operator_csv(::testing::TempDir() + "does_not_exist.csv"), FileError);
}

TEST(Operators, SpringToCursor) {
  SpringOperator hand(100, 2, 18);
  hand.set_cursor(0.01);
  EXPECT_NEAR(hand.force_N(0, 0.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(hand.force_N(0, 0.0, 0.5), 0.0, 1e-12);
  hand.set_cursor(1.0);
  EXPECT_EQ(hand.force_N(0, 0.0, 0.0), 18.0);  // clipped at the hand's maximum
}
