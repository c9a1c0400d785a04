// Scores, pass criteria and the proficiency benchmark of an attempt (issue 15;
// docs/training.md "Scores").
//
// score = 100 (0.55 A + 0.15 T + 0.15 S + 0.15 E) 0.5^d, each part in [0, 1]:
//   A accuracy    the exercise's own (the gap, force, depth or particle error
//                 against its tolerance; the answer; the time in the window),
//   T time        1 - time / time limit,
//   S smoothness  1 - log10(NJ / sqrt(360)) / 6: a minimum-jerk move scores 1,
//                 six decades more normalised jerk score 0 (NJ grows as T^2.5
//                 with the duration, and attempts with holds last seconds),
//   E economy     1 - peak tip force / the tip's damage limit,
//   d             the tip-damage events (each halves the score).
// Passed = the exercise's task criteria (course.json "pass_criteria", coded
// in scoring.cpp) and a score at or above the level's proficiency benchmark,
// which is derived from the expert model's performance (benchmarks.json,
// written by `telenano train benchmark`: 80 % of the expert's mean score
// over five seeds, rounded down).
#pragma once

#include <string>

#include "app/training/attempt.hpp"
#include "app/training/course.hpp"
#include "physics/core/json.hpp"

namespace telenano::training {

struct ScoreParts {
  double accuracy = 0, time = 0, smoothness = 0, economy = 0;
  int damage_events = 0;
  double score() const;
};

// Fills attempt.score, .passed, .failures and .pass_score from its metrics.
void judge_attempt(const Exercise& exercise, const ExerciseLevel& level, Attempt& attempt, bool lost, bool touched);
ScoreParts score_parts(const Exercise& exercise, const ExerciseLevel& level, const Attempt& attempt, bool lost,
                       bool touched);

// The proficiency benchmarks (assets/training/benchmarks.json): the pass score
// of each exercise and level; 0 when the file has none for it.
double pass_score(const std::string& exercise, int level);
constexpr double kBenchmarkFraction = 0.8;  // of the expert's mean score
constexpr int kBenchmarkSeeds = 5;

// What proficiency means for this exercise and level, in one sentence.
std::string proficiency_text(const Exercise& exercise, int level);

// The attempt as the JSON object `telenano train run` prints.
json::Value attempt_to_json(const Exercise& exercise, const Attempt& attempt, const std::string& trainee);

}  // namespace telenano::training
