// Proficiency-based progression (issue 15; Gallagher et al. 2005): a trainee
// works at the lowest level not yet mastered; passing it on the exercise's
// number of consecutive attempts (course.json "proficiency_passes") makes
// the trainee proficient there and opens the next level. The guidance
// (haptic fixtures) fades with the streak: strength 1 - streak / passes,
// off once proficient.
#pragma once

#include <string>
#include <vector>

#include "app/training/course.hpp"
#include "app/training/training_db.hpp"
#include "physics/core/json.hpp"

namespace telenano::training {

struct ExerciseProgress {
  std::string exercise;
  int attempts = 0;
  int level_reached = 1;            // the highest level opened
  std::vector<int> proficient_levels;
  bool proficient = false;          // proficient at level_reached (the last level of the exercise)
  int streak = 0;                   // consecutive passes at level_reached
  int passes_needed = 3;
  double best_score = 0;
  int damage_events = 0;
  double guidance = 1;              // the fixtures' strength for the next attempt
};

// From the attempts (oldest first); attempts at a level other than the one
// open at that time count toward nothing but the totals.
ExerciseProgress exercise_progress(const Exercise& exercise, const std::vector<AttemptRow>& attempts);
std::vector<ExerciseProgress> course_progress(const Course& course, const std::vector<AttemptRow>& attempts);

// `telenano train progress`: {"trainee", "attempts": [...], "exercises": [...]}.
json::Value progress_to_json(const std::string& trainee, const std::vector<ExerciseProgress>& progress,
                             const std::vector<AttemptRow>& attempts);

}  // namespace telenano::training
