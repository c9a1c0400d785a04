#include "app/training/progress.hpp"

#include <algorithm>

namespace telenano::training {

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

std::vector<ExerciseProgress> course_progress(const Course& course, const std::vector<AttemptRow>& rows) {
  std::vector<ExerciseProgress> out;
  for (const Exercise& e : course.exercises) out.push_back(exercise_progress(e, rows));
  return out;
}

json::Value progress_to_json(const std::string& trainee, const std::vector<ExerciseProgress>& progress,
                             const std::vector<AttemptRow>& rows) {
  json::Value out;
  out["trainee"] = trainee;
  json::Array attempts;
  for (const AttemptRow& r : rows) {
    json::Value a;
    a["id"] = double(r.id);
    a["exercise"] = r.exercise;
    a["level"] = r.level;
    a["started_utc"] = r.started_utc;
    a["passed"] = r.passed;
    a["score"] = r.score;
    a["guidance"] = r.guidance;
    a["tip_damage_events"] = r.tip_damage_events;
    a["operator"] = r.operator_name;
    attempts.push_back(std::move(a));
  }
  out["attempts"] = std::move(attempts);
  json::Array list;
  for (const ExerciseProgress& p : progress) {
    json::Value e;
    e["exercise"] = p.exercise;
    e["attempts"] = p.attempts;
    e["level_reached"] = p.level_reached;
    e["proficient"] = p.proficient;
    json::Array levels;
    for (int l : p.proficient_levels) levels.emplace_back(double(l));
    e["proficient_levels"] = std::move(levels);
    e["consecutive_passes"] = p.streak;
    e["passes_needed"] = p.passes_needed;
    e["best_score"] = p.best_score;
    e["tip_damage_events"] = p.damage_events;
    e["guidance"] = p.guidance;
    list.push_back(std::move(e));
  }
  out["exercises"] = std::move(list);
  return out;
}

}  // namespace telenano::training
