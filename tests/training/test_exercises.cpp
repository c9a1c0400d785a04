// Every exercise of the course, headless, with both operator models
// (issue 15: the expert passes each at level 1; the novice fails `touch` with
// tip-damage events). Each attempt is seconds of simulated time on the
// simulated clock (well under a second of wall time).
#include <gtest/gtest.h>

#include <cmath>

#include "app/training/attempt.hpp"
#include "app/training/course.hpp"
#include "app/training/scoring.hpp"
#include "physics/core/error.hpp"

using namespace telenano::training;

namespace {
Attempt attempt(const std::string& id, const std::string& op, int level = 1) {
  const Course& course = default_course();
  AttemptOptions o;
  o.operator_spec = op;
  o.level = level;
  return run_attempt(course, course.exercise(id), o);
}
std::string why(const Attempt& a) {
  std::string s;
  for (const auto& f : a.failures) s += f + "; ";
  return s + "score " + std::to_string(a.score);
}
}  // namespace

class ExpertAtLevelOne : public ::testing::TestWithParam<const char*> {};

TEST_P(ExpertAtLevelOne, Passes) {
  const Attempt a = attempt(GetParam(), "builtin:expert");
  EXPECT_TRUE(a.passed) << GetParam() << ": " << why(a);
  EXPECT_EQ(a.metrics.tip_damage_events, 0);
  EXPECT_TRUE(a.completed || a.exercise == "discriminate") << why(a);
  // The benchmark is 80 % of the expert's mean over five seeds: seed 1
  // scores above it, and it is not zero (the file has the exercise).
  EXPECT_GT(a.pass_score, 0) << "assets/training/benchmarks.json lacks " << GetParam();
  EXPECT_GE(a.score, a.pass_score);
  EXPECT_GT(a.metrics.path_length_m, 0);
  EXPECT_LT(a.metrics.time_s, level_of(default_course().exercise(GetParam()), 1).time_limit_s);
}

TEST_P(ExpertAtLevelOne, TheNoviceDoesNotPass) {
  const Attempt novice = attempt(GetParam(), "builtin:novice");
  EXPECT_FALSE(novice.passed) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Course, ExpertAtLevelOne,
                         ::testing::Values("approach", "touch", "indent", "discriminate", "follow", "push", "assemble"));

// The novice cruises into the surface and reacts a reaction time late: the
// tip force overshoots the window past the tip's damage limit (300 nN for the
// 20 nm silicon tip), the tip is blunted (a larger radius afterwards) and the
// attempt fails.
TEST(Novice, DamagesTheTipInTouch) {
  const Attempt a = attempt("touch", "builtin:novice");
  EXPECT_FALSE(a.passed);
  ASSERT_GE(a.metrics.tip_damage_events, 1);
  ASSERT_EQ(a.damage.size(), std::size_t(a.metrics.tip_damage_events));
  const DamageEvent& first = a.damage.front();
  EXPECT_GT(first.peak_ratio, 1.0);
  EXPECT_NEAR(first.radius_before_m, 20e-9, 1e-15);
  EXPECT_NEAR(first.radius_after_m, first.radius_before_m * std::pow(first.peak_ratio, 1.5), 1e-15);
  EXPECT_GT(a.metrics.peak_force_N, a.metrics.extra_value("tip_limit_N") * 0.8);
  // The trace carries the blunted radius from the event on.
  EXPECT_GT(a.trace.back().tip_radius_m, 20e-9);
  const Attempt expert = attempt("touch", "builtin:expert");
  EXPECT_LT(expert.metrics.peak_force_N, a.metrics.peak_force_N);
}

// Guidance: the soft wall of `indent` pushes back beyond the target depth,
// and an attempt records its strength.
TEST(Guidance, TheWallActsOnlyPastTheTarget) {
  const Course& course = default_course();
  AttemptOptions o;
  o.operator_spec = "builtin:novice";
  o.guidance = 1;
  const Attempt a = run_attempt(course, course.exercise("indent"), o);
  EXPECT_EQ(a.guidance, 1);
  const double target = level_of(course.exercise("indent"), 1).target_depth_m;
  bool pushed = false;
  for (const AttemptSample& s : a.trace) {
    if (s.depth_m < target) {
      EXPECT_EQ(s.fixture_F_N, 0) << s.t_s;  // nothing before the wall
    }
    if (s.fixture_F_N < 0) pushed = true;
  }
  EXPECT_TRUE(pushed) << "the novice overshoots the depth, the wall must have pushed back";
}

// The link-delay hook: a level asking for one is refused in one line until
// the network link exists.
TEST(Course, LinkDelayIsRefusedUntilTheLinkExists) {
  Course course = default_course();
  course.exercises[0].levels[0].link_delay_s = 0.1;
  AttemptOptions o;
  try {
    run_attempt(course, course.exercises[0], o);
    FAIL() << "accepted a link delay";
  } catch (const telenano::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no network link"), std::string::npos) << e.what();
  }
}
