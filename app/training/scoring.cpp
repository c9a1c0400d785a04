#include "app/training/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "app/edge/assets.hpp"
#include "app/training/motion_metrics.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::training {

namespace {
constexpr double kMinimumJerk = 18.973665961010276;  // sqrt(360), motion_metrics.hpp
constexpr double kJerkDecades = 6;                   // NJ this many decades above it scores 0

double unit(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; }

// The members of an attempt's JSON (docs/training.md), in its order.
const json::Fields<AttemptMetrics> kMetricFields = {
    TELENANO_JSON_MEMBERS(AttemptMetrics, time_s, peak_force_N, tip_damage_events),
    json::field_or_null("position_error_m", &AttemptMetrics::position_error_m),
    TELENANO_JSON_MEMBERS(AttemptMetrics, path_length_m, normalized_jerk)};
const json::Fields<DamageEvent> kDamageFields = {
    TELENANO_JSON_MEMBERS(DamageEvent, t_s, kind, load_N, lateral_N, peak_ratio, radius_before_m, radius_after_m)};
}  // namespace

double ScoreParts::score() const {
  const double s = 100 * (0.55 * accuracy + 0.15 * time + 0.15 * smoothness + 0.15 * economy);
  return s * std::pow(0.5, damage_events);
}

ScoreParts score_parts(const Exercise& ex, const ExerciseLevel& L, const Attempt& a, bool lost, bool touched) {
  const AttemptMetrics& m = a.metrics;
  ScoreParts p;
  p.damage_events = m.tip_damage_events;
  p.time = unit(1 - m.time_s / L.time_limit_s);
  p.smoothness = m.normalized_jerk > 0 ? unit(1 - std::log10(std::max(m.normalized_jerk, kMinimumJerk) / kMinimumJerk) / kJerkDecades) : 0;
  const double limit = m.extra_value("tip_limit_N", 0);
  p.economy = limit > 0 ? unit(1 - m.peak_force_N / limit) : 0;
  const double held = L.hold_s > 0 ? unit(m.extra_value("hold_s") / L.hold_s) : 0;
  switch (ex.kind) {
    case ExerciseKind::approach:
      p.accuracy = touched ? 0 : a.completed ? unit(1 - m.position_error_m / L.tolerance_m) : 0.5 * held;
      break;
    case ExerciseKind::touch:
      p.accuracy = a.completed ? unit(1 - m.extra_value("force_rms_error_N", 1) / L.force_tolerance_N) : 0.5 * held;
      break;
    case ExerciseKind::indent:
      p.accuracy = a.completed ? unit(1 - m.position_error_m / L.tolerance_m) : 0.5 * held;
      break;
    case ExerciseKind::discriminate:
      p.accuracy = m.extra_value("correct");
      break;
    case ExerciseKind::follow:
      p.accuracy = unit(m.extra_value("in_window_fraction"));
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble:
      p.accuracy = unit(1 - m.position_error_m / (2 * L.target_radius_m)) * (lost ? 0.5 : 1.0);
      break;
  }
  return p;
}

void judge_attempt(const Exercise& ex, const ExerciseLevel& L, Attempt& a, bool lost, bool touched) {
  const AttemptMetrics& m = a.metrics;
  std::vector<std::string>& why = a.failures;
  why.clear();
  if (m.tip_damage_events > 0) why.push_back(std::to_string(m.tip_damage_events) + " tip-damage event(s)");
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) why.push_back(what);
  };
  switch (ex.kind) {
    case ExerciseKind::approach:
      need(!touched, "touched the surface (a jump to contact counts)");
      need(a.completed, "did not hold the gap within the tolerance for the hold time");
      break;
    case ExerciseKind::touch:
      need(a.completed, "did not hold the force inside the window for the hold time");
      break;
    case ExerciseKind::indent:
      need(a.completed, "did not hold the depth within the tolerance for the hold time");
      break;
    case ExerciseKind::discriminate:
      need(m.extra_value("correct") == 1, "named the wrong region");
      break;
    case ExerciseKind::follow:
      need(m.extra_value("in_window_fraction") >= 0.8, "the force was inside the window for less than 80 % of the line");
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble:
      need(!lost, "lost the particle (it slid off the tip or off the line)");
      need(m.position_error_m <= L.target_radius_m, "a particle ended outside its target circle");
      need(ex.kind == ExerciseKind::push || a.completed, "the pattern was not finished within the time limit");
      break;
  }
  a.score = std::round(10 * score_parts(ex, L, a, lost, touched).score()) / 10;
  a.pass_score = pass_score(ex.id, L.level);
  need(a.score >= a.pass_score, "score " + json::format_number(a.score) + " below the proficiency benchmark " +
                                    json::format_number(a.pass_score));
  a.passed = why.empty();
}

double pass_score(const std::string& exercise, int level) {
  static const std::map<std::pair<std::string, int>, double> table = [] {
    std::map<std::pair<std::string, int>, double> t;
    const std::string path = edge::assets_dir() + "/training/benchmarks.json";
    if (!std::filesystem::exists(path)) return t;
    const json::Value doc = json::parse_file(path);
    if (const json::Value* list = doc.find("benchmarks"))
      for (const json::Value& b : list->as_array())
        t[{b.find("exercise")->as_string(), int(b.find("level")->as_number())}] = b.find("pass_score")->as_number();
    return t;
  }();
  const auto it = table.find({exercise, level});
  return it == table.end() ? 0.0 : it->second;
}

std::string proficiency_text(const Exercise& ex, int level) {
  return ex.proficiency + " Proficient at level " + std::to_string(level) + ": " +
         std::to_string(ex.proficiency_passes) + " consecutive passes, each meeting the task criteria with a score of at least " +
         json::format_number(pass_score(ex.id, level)) +
         " (80 % of the expert model's mean score); the next level opens then.";
}

json::Value attempt_to_json(const Exercise& ex, const Attempt& a, const std::string& trainee) {
  json::Value out;
  out["exercise"] = a.exercise;
  out["level"] = a.level;
  out["trainee"] = trainee.empty() ? json::Value(nullptr) : json::Value(trainee);
  out["passed"] = a.passed;
  out["score"] = a.score;
  json::Value m = json::object(a.metrics, kMetricFields);
  for (const auto& [k, v] : a.metrics.extra) m[k] = json::number_or_null(v);
  out["metrics"] = std::move(m);
  out["proficiency"] = proficiency_text(ex, a.level);
  out["pass_score"] = a.pass_score;
  out["completed"] = a.completed;
  json::Array failures;
  for (const auto& f : a.failures) failures.push_back(f);
  out["failures"] = std::move(failures);
  out["damage_events"] = json::array(a.damage, kDamageFields);
  out["operator"] = a.operator_name;
  out["seed"] = double(a.seed);
  out["guidance"] = a.guidance;
  return out;
}

}  // namespace telenano::training
