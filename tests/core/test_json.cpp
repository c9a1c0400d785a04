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

// Duplicate keys are found by hashing past 16 members: 100 000 keys (the
// 1.1 MB --params that took 80 s) parse in one pass and a duplicate at the
// end is still caught. The limits say how many keys and how deep.
TEST(Json, ManyKeysParseInOnePassAndStillFindDuplicates) {
  std::string text = "{";
  for (int k = 0; k < 100000; ++k) text += (k ? ",\"k" : "\"k") + std::to_string(k) + "\":" + std::to_string(k);
  json::Limits roomy;
  roomy.max_keys = 200000;
  const json::Value v = json::parse(text + "}", "many.json", roomy);
  EXPECT_EQ(v.as_object().size(), 100000u);
  EXPECT_EQ(v.as_object().back().second.as_number(), 99999);
  try {
    json::parse(text + ",\"k77\":0}", "dup.json", roomy);
    FAIL() << "the duplicate key k77 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key \"k77\""), std::string::npos) << e.what();
  }
  // The default caps refuse such a document outright.
  try {
    json::parse(text + "}", "many.json");
    FAIL() << "100 000 keys passed the default cap";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 65536 keys"), std::string::npos) << e.what();
  }
  json::Limits shallow;
  shallow.max_depth = 3;
  EXPECT_THROW(json::parse("[[[[1]]]]", "deep.json", shallow), InputError);
  EXPECT_NO_THROW(json::parse("[[[1]]]", "deep.json", shallow));
}

// RFC 8259 text is UTF-8: a Latin-1 µ in a parameter file is an error with
// its place, not a character that turns into something else.
TEST(Json, StringsThatAreNotUtf8AreRefused) {
  try {
    json::parse("{\"unit\": \"\xB5m\"}", "latin1.json");
    FAIL() << "Latin-1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("latin1.json:1:11: invalid UTF-8 in a string (byte 0xb5"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(json::parse("\"\xC2\xB5m\"").as_string(), "\xC2\xB5m");  // UTF-8 µm
  EXPECT_THROW(json::parse("\"\xED\xA0\x80\""), InputError);           // an encoded surrogate
  EXPECT_THROW(json::parse("\"\xC0\xAF\""), InputError);               // an overlong '/'
}

// What the writer prints is valid UTF-8 with nothing a terminal acts on:
// ESC, DEL, C1 controls and bidi overrides as \u escapes, stray bytes as
// their Latin-1 characters.
TEST(Json, WrittenStringsAreSafeToPrint) {
  const json::Value v(std::string("a\x1b[2Jb\x7f\xC2\x9B\xE2\x80\xAE\xFF\n"));
  EXPECT_EQ(v.dump(), "\"a\\u001b[2Jb\\u007f\\u009b\\u202e\xC3\xBF\\n\"");
  EXPECT_EQ(json::parse(v.dump()).dump(), v.dump());  // and it reads back as it was written
}
