// The JSON reader/writer: round trips, exact numbers, and clear errors.
#include <gtest/gtest.h>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

using namespace telenano;

TEST(Json, RoundTripKeepsOrderAndValues) {
  const std::string text = R"({"b": 1, "a": [true, null, "x\"y\n", -2.5e-9], "c": {"d": 0.1}})";
  const json::Value v = json::parse(text);
  EXPECT_EQ(v.as_object()[0].first, "b");
  EXPECT_EQ(json::parse(v.dump()).dump(), v.dump());
  EXPECT_DOUBLE_EQ(v.find("a")->as_array()[3].as_number(), -2.5e-9);
  EXPECT_EQ(v.find("a")->as_array()[2].as_string(), "x\"y\n");
}

TEST(Json, NumbersRoundTripExactly) {
  for (double x : {0.1, 1.0 / 3.0, 6.02214076e23, -1e-300, 2.03e-19}) {
    EXPECT_EQ(json::parse(json::format_number(x)).as_number(), x);
  }
}

TEST(Json, ErrorsNameLineAndColumn) {
  try {
    json::parse("{\n  \"a\": 1,\n  \"a\": 2\n}", "p.json");
    FAIL() << "duplicate key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.json:3:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(json::parse("[1, 2"), InputError);
  EXPECT_THROW(json::parse("01"), InputError);
  EXPECT_THROW(json::parse(std::string(1000, '[')), InputError);  // depth limit, not a stack overflow
}
