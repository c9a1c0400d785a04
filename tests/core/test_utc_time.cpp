// The timestamp the files and JSON outputs write: ISO 8601 UTC to the
// second, and the time it was called (read back with timegm).
#include <gtest/gtest.h>

#include <ctime>
#include <regex>

#include "physics/core/utc_time.hpp"

using namespace telenano;

TEST(UtcTime, IsIso8601UtcToTheSecondAndNow) {
  const std::time_t before = std::time(nullptr);
  const std::string text = core::utc_now();
  const std::time_t after = std::time(nullptr);
  ASSERT_TRUE(std::regex_match(text, std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)"))) << text;
  std::tm tm{};
  ASSERT_NE(strptime(text.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm), nullptr);
  const std::time_t read = timegm(&tm);
  // Whole seconds: the text lies between the two readings of the clock.
  EXPECT_GE(read, before);
  EXPECT_LE(read, after);
}
