// Strict command-line parsing: bad values are errors naming the option.
#include <gtest/gtest.h>

#include "app/cli/cli_args.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using telenano::app::Args;

namespace {
Args make() {
  Args a("telenano t", "[options] FILE", "test");
  a.option("--pixels", "N[,M]", "pixels").option("--size-m", "X", "size").flag("--quiet", "q").positional("FILE", "in");
  a.alias("-q", "--quiet");
  return a;
}
std::string error_of(const std::vector<std::string>& argv, void (*use)(const Args&)) {
  Args a = make();
  try {
    a.parse(argv);
    use(a);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CliArgs, ParsesTypedValues) {
  Args a = make();
  ASSERT_TRUE(a.parse({"in.gwy", "--pixels=64,32", "--size-m", "1e-6", "-q"}));
  EXPECT_EQ(a.positional_at(0), "in.gwy");
  EXPECT_EQ(a.numbers("--pixels", 1, 2, 1, 4096), (std::vector<double>{64, 32}));
  EXPECT_DOUBLE_EQ(a.number("--size-m", 0, 0, 1), 1e-6);
  EXPECT_TRUE(a.has("--quiet"));
}

TEST(CliArgs, RejectsBadInputWithTheOptionName) {
  auto none = [](const Args&) {};
  EXPECT_NE(error_of({"f", "--nope"}, none).find("unknown option --nope"), std::string::npos);
  EXPECT_NE(error_of({}, none).find("missing FILE"), std::string::npos);
  EXPECT_NE(error_of({"f", "--size-m", "abc"}, [](const Args& a) { a.number("--size-m", 0, 0, 1); })
                .find("--size-m: 'abc' is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of({"f", "--size-m", "5"}, [](const Args& a) { a.number("--size-m", 0, 0, 1); }).find("outside"),
            std::string::npos);
  EXPECT_NE(error_of({"f", "--size-m", "nan"}, [](const Args& a) { a.number("--size-m", 0, 0, 1); }).find("finite"),
            std::string::npos);
}
