#include "app/training/progress.hpp"

#include <algorithm>

#include "physics/core/json_fields.hpp"

namespace telenano::training {

namespace {
// The members of `train progress`'s JSON (docs/training.md), in its order.
const json::Fields<AttemptRow> kAttemptFields = {
    TELENANO_JSON_MEMBERS(AttemptRow, id, exercise, level, started_utc, passed, score, guidance, tip_damage_events),
    json::field("operator", &AttemptRow::operator_name)};
const json::Fields<ExerciseProgress> kProgressFields = {
    TELENANO_JSON_MEMBERS(ExerciseProgress, exercise, attempts, level_reached, proficient, proficient_levels),
    json::field("consecutive_passes", &ExerciseProgress::streak),
    TELENANO_JSON_MEMBERS(ExerciseProgress, passes_needed, best_score),
    json::field("tip_damage_events", &ExerciseProgress::damage_events),
    TELENANO_JSON_MEMBERS(ExerciseProgress, guidance)};
}  // namespace

ExerciseProgress exercise_progress(const Exercise& ex, const std::vector<AttemptRow>& rows) {
  ExerciseProgress p;
  p.exercise = ex.id;
  p.passes_needed = ex.proficiency_passes;
  const int top = int(ex.levels.size());
  for (const AttemptRow& r : rows) {
    if (r.exercise != ex.id) continue;
    ++p.attempts;
    p.best_score = std::max(p.best_score, r.score);
    p.damage_events += r.tip_damage_events;
    if (r.level != p.level_reached || p.proficient) continue;
    p.streak = r.passed ? p.streak + 1 : 0;
    if (p.streak >= p.passes_needed) {
      p.proficient_levels.push_back(p.level_reached);
      p.streak = 0;
      if (p.level_reached < top)
        ++p.level_reached;
      else
        p.proficient = true;
    }
  }
  p.guidance = p.proficient ? 0.0 : std::max(0.0, 1.0 - double(p.streak) / double(p.passes_needed));
  return p;
}

double attempt_guidance(const ExerciseProgress& progress, int level) {
  return level == progress.level_reached ? progress.guidance : 0.0;
}

std::vector<ExerciseProgress> course_progress(const Course& course, const std::vector<AttemptRow>& rows) {
  std::vector<ExerciseProgress> out;
  for (const Exercise& e : course.exercises) out.push_back(exercise_progress(e, rows));
  return out;
}

json::Value progress_to_json(const std::string& trainee, const std::vector<ExerciseProgress>& progress,
                             const std::vector<AttemptRow>& rows) {
  json::Value out;
  out["trainee"] = trainee;
  out["attempts"] = json::array(rows, kAttemptFields);
  out["exercises"] = json::array(progress, kProgressFields);
  return out;
}

}  // namespace telenano::training
