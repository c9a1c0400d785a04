// The course file's validation, the score's arithmetic and the proficiency
// progression, each on values computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "app/training/course.hpp"
#include "app/training/progress.hpp"
#include "app/training/scoring.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

using namespace telenano;
using namespace telenano::training;

TEST(Course, HasTheIssuesExercises) {
  const Course& c = default_course();
  for (const char* id : {"approach", "touch", "indent", "discriminate", "follow", "push", "assemble"}) {
    const Exercise& e = c.exercise(id);
    EXPECT_FALSE(e.instructions.empty()) << id;
    EXPECT_GE(e.levels.size(), 2u) << id;
  }
  EXPECT_GT(c.tip.yield_strength_Pa, 0);
}

namespace {
std::string refusal(const std::string& text) {
  try {
    course_from_json(json::parse(text), "course.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
const char* kTip = R"("tip": {"material": "si", "yield_strength_Pa": 5e9, "fracture_strength_Pa": 7e9})";
}  // namespace

TEST(Course, RefusesBadFilesInOneLineNamingTheKey) {
  const std::string level = R"({"level": 1, "preset": "thesis-6.7.1", "alpha_p": 1e-5, "alpha_f": 1e6, "time_limit_s": 10,
      "target_force_N": 1e-7, "force_tolerance_N": 2e-8, "hold_s": 1})";
  auto doc = [&](const std::string& lv) {
    return std::string("{") + kTip + R"(, "exercises": [{"id": "touch", "title": "t", "instructions": "i", "levels": [)" +
           lv + "]}]}";
  };
  EXPECT_EQ(refusal(doc(level)), "");
  std::string bad = level;
  bad.replace(bad.find("\"hold_s\""), 8, "\"hold_ss\"");
  EXPECT_NE(refusal(doc(bad)).find("unknown key 'hold_ss'"), std::string::npos) << refusal(doc(bad));
  bad = level;
  bad.replace(bad.find("1e-5"), 4, "2");
  EXPECT_NE(refusal(doc(bad)).find("'alpha_p' = 2 is outside [1e-12, 1]"), std::string::npos) << refusal(doc(bad));
  bad = level;
  bad.replace(bad.find(", \"hold_s\": 1"), 13, "");
  EXPECT_NE(refusal(doc(bad)).find("needs 'hold_s'"), std::string::npos) << refusal(doc(bad));
  EXPECT_NE(refusal(doc(level + "," + level)).find("expected 2"), std::string::npos);  // two levels named 1
}

// The score's arithmetic on a made-up touch attempt: time 10 s of 30 (T =
// 2/3), NJ = 100 sqrt(360) (two decades above minimum jerk: S = 1 - 2/6 =
// 2/3), peak force 150 nN against a 300 nN limit (E = 1/2), the hold's rms
// error 10 nN against 40 nN (A = 3/4): 100 (0.55*0.75 + 0.15*(2/3) +
// 0.15*(2/3) + 0.15*0.5) = 68.75; one damage event halves it: 34.375.
TEST(Scoring, PartsAndScoreByHand) {
  const Exercise& touch = default_course().exercise("touch");
  ExerciseLevel L = level_of(touch, 1);
  L.time_limit_s = 30, L.force_tolerance_N = 40e-9, L.hold_s = 2;
  Attempt a;
  a.completed = true;
  a.metrics.time_s = 10;
  a.metrics.normalized_jerk = 100 * std::sqrt(360.0);
  a.metrics.peak_force_N = 150e-9;
  a.metrics.extra = {{"tip_limit_N", 300e-9}, {"hold_s", 2}, {"force_rms_error_N", 10e-9}};
  const ScoreParts p = score_parts(touch, L, a, false, false);
  EXPECT_NEAR(p.accuracy, 0.75, 1e-12);
  EXPECT_NEAR(p.time, 2.0 / 3, 1e-12);
  EXPECT_NEAR(p.smoothness, 2.0 / 3, 1e-12);
  EXPECT_NEAR(p.economy, 0.5, 1e-12);
  EXPECT_NEAR(p.score(), 68.75, 1e-9);
  a.metrics.tip_damage_events = 1;
  EXPECT_NEAR(score_parts(touch, L, a, false, false).score(), 34.375, 1e-9);
  judge_attempt(touch, L, a, false, false);
  EXPECT_FALSE(a.passed);
  EXPECT_EQ(a.failures.front(), "1 tip-damage event(s)");
}

namespace {
AttemptRow row(const std::string& ex, int level, bool passed, double score) {
  AttemptRow r;
  r.exercise = ex, r.level = level, r.passed = passed, r.score = score;
  return r;
}
}  // namespace

// Three consecutive passes open the next level; a failure resets the streak;
// attempts at another level count only in the totals; the guidance fades as
// 1 - streak/3 and is off once the last level is mastered.
TEST(Progress, ConsecutivePassesOpenTheNextLevel) {
  const Exercise& e = default_course().exercise("approach");  // 3 levels, 3 passes
  ASSERT_EQ(e.proficiency_passes, 3);
  std::vector<AttemptRow> rows = {row("approach", 1, true, 80), row("approach", 1, false, 40),
                                  row("approach", 1, true, 81), row("approach", 1, true, 82),
                                  row("touch", 1, true, 90),     row("approach", 2, true, 70)};
  ExerciseProgress p = exercise_progress(e, rows);
  EXPECT_EQ(p.attempts, 5);
  EXPECT_EQ(p.level_reached, 1);
  EXPECT_EQ(p.streak, 2);
  EXPECT_NEAR(p.guidance, 1.0 / 3, 1e-12);
  rows.insert(rows.begin() + 4, row("approach", 1, true, 83));  // the third in a row
  p = exercise_progress(e, rows);
  EXPECT_EQ(p.level_reached, 2);
  EXPECT_EQ(p.proficient_levels, std::vector<int>{1});
  EXPECT_EQ(p.streak, 1);  // the level-2 pass after it
  EXPECT_FALSE(p.proficient);
  EXPECT_EQ(p.best_score, 83);
  for (int level = 2; level <= 3; ++level)
    for (int k = 0; k < 3; ++k) rows.push_back(row("approach", level, true, 75));
  p = exercise_progress(e, rows);
  EXPECT_EQ(p.level_reached, 3);
  EXPECT_TRUE(p.proficient);
  EXPECT_EQ(p.guidance, 0);
}
