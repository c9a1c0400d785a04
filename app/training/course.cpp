#include "app/training/course.hpp"

#include <algorithm>

#include "app/edge/assets.hpp"
#include "haptics/devices/param_fields.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::training {

namespace {

constexpr ExerciseKind kKinds[] = {ExerciseKind::approach, ExerciseKind::touch,  ExerciseKind::indent,
                                   ExerciseKind::discriminate, ExerciseKind::follow, ExerciseKind::push,
                                   ExerciseKind::assemble};

ExerciseKind kind_from_name(const std::string& name, const std::string& where) {
  for (ExerciseKind k : kKinds)
    if (name == exercise_kind_name(k)) return k;
  throw InputError(where + ": unknown exercise kind '" + name +
                   "' (expected approach|touch|indent|discriminate|follow|push|assemble)");
}

void read_particles(const json::Value& list, std::vector<ParticleGoal>& out, const std::string& where) {
  const json::Array& items = list.as_array();
  if (items.empty() || items.size() > 8) throw InputError(where + ": 'particles' must hold 1 to 8 particles");
  out.clear();
  for (std::size_t i = 0; i < items.size(); ++i) {
    ParticleGoal p;
    haptics::FieldReader r(items[i], where + " particles[" + std::to_string(i) + "]");
    std::vector<double> at, to;
    r.numbers("at_m", at, 0, 100e-6, 2, 2).numbers("target_m", to, 0, 100e-6, 2, 2);
    r.finish();
    if (at.empty() || to.empty()) throw InputError(r.source() + ": needs 'at_m' and 'target_m' ([x, y] in m)");
    p.x_m = at[0], p.y_m = at[1], p.target_x_m = to[0], p.target_y_m = to[1];
    out.push_back(p);
  }
}

ExerciseLevel read_level(const json::Value& v, const std::string& where, int expected_level) {
  ExerciseLevel L;
  haptics::FieldReader r(v, where);
  r.integer("level", L.level, 1, 20)
      .text("preset", L.preset)
      .text("set", L.overrides)
      .number("alpha_p", L.alpha_p, 1e-12, 1)
      .number("alpha_f", L.alpha_f, 1, 1e12)
      .number("K_f", L.K_f, 0, 100)
      .number("time_limit_s", L.time_limit_s, 1, 600)
      .number("link_delay_s", L.link_delay_s, 0, 10)
      .number("initial_gap_m", L.initial_gap_m, 1e-9, 10e-6)
      .number("target_gap_m", L.target_gap_m, 0, 1e-6)
      .number("target_depth_m", L.target_depth_m, 0, 1e-6)
      .number("tolerance_m", L.tolerance_m, 0, 10e-6)
      .number("target_force_N", L.target_force_N, 0, 1e-5)
      .number("force_tolerance_N", L.force_tolerance_N, 0, 1e-5)
      .number("hold_s", L.hold_s, 0, 60)
      .numbers("region_moduli_Pa", L.region_moduli_Pa, 1e3, 2e12, 2, 6)
      .numbers("region_work_J_per_m2", L.region_work_J_per_m2, 0, 10, 2, 6)
      .text("judge", L.judge)
      .number("grating_pitch_m", L.grating_pitch_m, 10e-9, 100e-6)
      .number("grating_step_m", L.grating_step_m, 0, 1e-6)
      .number("scan_length_m", L.scan_length_m, 0, 100e-6)
      .number("scan_speed_m_per_s", L.scan_speed_m_per_s, 0, 1e-3)
      .number("target_radius_m", L.target_radius_m, 0, 10e-6)
      .number("guidance_wall_stiffness_N_per_m", L.guidance_wall_stiffness_N_per_m, 0, 1e5)
      .number("guidance_force_N", L.guidance_force_N, 0, 18);
  if (const json::Value* p = r.array("particles")) read_particles(*p, L.particles, where);
  r.finish();
  if (L.level != expected_level)
    throw InputError(where + ": 'level' = " + std::to_string(L.level) + " but levels must be numbered 1, 2, ... in order (expected " +
                     std::to_string(expected_level) + ")");
  if (L.preset.empty()) throw InputError(where + ": 'preset' is required");
  if (!(L.alpha_p > 0 && L.alpha_f > 0)) throw InputError(where + ": 'alpha_p' and 'alpha_f' are required");
  if (!(L.time_limit_s > 0)) throw InputError(where + ": 'time_limit_s' is required");
  if (L.judge != "softest" && L.judge != "stickiest")
    throw InputError(where + ": 'judge' = '" + L.judge + "' (expected softest|stickiest)");
  return L;
}

// What each kind needs from its levels (one line naming the missing key).
void check_level(ExerciseKind kind, const ExerciseLevel& L, const std::string& where) {
  auto need = [&](bool ok, const char* key) {
    if (!ok) throw InputError(where + ": a '" + std::string(exercise_kind_name(kind)) + "' level needs '" + key + "'");
  };
  switch (kind) {
    case ExerciseKind::approach:
      need(L.target_gap_m > 0, "target_gap_m"), need(L.tolerance_m > 0, "tolerance_m"), need(L.hold_s > 0, "hold_s");
      need(L.target_gap_m + L.tolerance_m < L.initial_gap_m, "initial_gap_m above target_gap_m + tolerance_m");
      break;
    case ExerciseKind::touch:
      need(L.target_force_N > 0, "target_force_N"), need(L.force_tolerance_N > 0, "force_tolerance_N");
      need(L.hold_s > 0, "hold_s");
      break;
    case ExerciseKind::indent:
      need(L.target_depth_m > 0, "target_depth_m"), need(L.tolerance_m > 0, "tolerance_m"), need(L.hold_s > 0, "hold_s");
      break;
    case ExerciseKind::discriminate:
      need(L.judge == "softest" ? L.region_moduli_Pa.size() >= 2 : L.region_work_J_per_m2.size() >= 2,
           L.judge == "softest" ? "region_moduli_Pa" : "region_work_J_per_m2");
      need(L.target_force_N > 0, "target_force_N (the probing force)");
      break;
    case ExerciseKind::follow:
      need(L.target_force_N > 0, "target_force_N"), need(L.force_tolerance_N > 0, "force_tolerance_N");
      need(L.scan_length_m > 0, "scan_length_m"), need(L.scan_speed_m_per_s > 0, "scan_speed_m_per_s");
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble:
      need(!L.particles.empty(), "particles"), need(L.target_radius_m > 0, "target_radius_m");
      need(kind == ExerciseKind::assemble || L.particles.size() == 1, "exactly one particle (push)");
      break;
  }
}

}  // namespace

const char* exercise_kind_name(ExerciseKind kind) {
  switch (kind) {
    case ExerciseKind::approach: return "approach";
    case ExerciseKind::touch: return "touch";
    case ExerciseKind::indent: return "indent";
    case ExerciseKind::discriminate: return "discriminate";
    case ExerciseKind::follow: return "follow";
    case ExerciseKind::push: return "push";
    case ExerciseKind::assemble: return "assemble";
  }
  return "?";
}

const Exercise& Course::exercise(const std::string& id) const {
  for (const Exercise& e : exercises)
    if (e.id == id) return e;
  throw InputError("unknown exercise '" + id + "' (expected " + exercise_ids() + ")");
}

std::string Course::exercise_ids() const {
  std::string ids;
  for (const Exercise& e : exercises) ids += (ids.empty() ? "" : "|") + e.id;
  return ids;
}

const ExerciseLevel& level_of(const Exercise& exercise, int level) {
  if (level < 1 || level > int(exercise.levels.size()))
    throw InputError("exercise '" + exercise.id + "' has levels 1 to " + std::to_string(exercise.levels.size()) +
                     ", not " + std::to_string(level));
  return exercise.levels[std::size_t(level - 1)];
}

Course course_from_json(const json::Value& doc, const std::string& origin) {
  Course c;
  c.origin = origin;
  haptics::FieldReader r(doc, origin);
  r.text("course", c.name).integer("version", c.version, 1, 1000);
  const json::Value* tip = r.object("tip");
  const json::Value* list = r.array("exercises");
  r.finish();
  if (!tip || !list) throw InputError(origin + ": needs 'tip' and 'exercises'");
  haptics::FieldReader t(*tip, origin + " tip");
  t.text("material", c.tip.name)
      .number("yield_strength_Pa", c.tip.yield_strength_Pa, 1e6, 1e12)
      .number("fracture_strength_Pa", c.tip.fracture_strength_Pa, 1e6, 1e12)
      .text("source", c.tip.source);
  t.finish();
  if (!(c.tip.yield_strength_Pa > 0 && c.tip.fracture_strength_Pa > 0))
    throw InputError(origin + " tip: needs 'yield_strength_Pa' and 'fracture_strength_Pa'");
  for (const json::Value& item : list->as_array()) {
    Exercise e;
    const std::string where = origin + " exercise " + std::to_string(c.exercises.size());
    haptics::FieldReader x(item, where);
    std::string kind;
    x.text("id", e.id).text("kind", kind).text("title", e.title).text("skill", e.skill)
        .text("instructions", e.instructions).text("pass_criteria", e.pass_criteria)
        .text("proficiency", e.proficiency).integer("proficiency_passes", e.proficiency_passes, 1, 20);
    const json::Value* levels = x.array("levels");
    x.finish();
    const std::string named = origin + " exercise '" + e.id + "'";
    if (e.id.empty() || e.title.empty() || e.instructions.empty())
      throw InputError(where + ": needs 'id', 'title' and 'instructions'");
    e.kind = kind_from_name(kind.empty() ? e.id : kind, named);
    if (!levels || levels->as_array().empty()) throw InputError(named + ": needs 'levels'");
    for (const json::Value& lv : levels->as_array()) {
      const std::string lw = named + " level " + std::to_string(e.levels.size() + 1);
      e.levels.push_back(read_level(lv, lw, int(e.levels.size()) + 1));
      check_level(e.kind, e.levels.back(), lw);
    }
    for (const Exercise& other : c.exercises)
      if (other.id == e.id) throw InputError(named + ": the id is used twice");
    c.exercises.push_back(std::move(e));
  }
  return c;
}

Course load_course(const std::string& path) { return course_from_json(json::parse_file(path), path); }

const Course& default_course() {
  static const Course course = load_course(edge::assets_dir() + "/training/course.json");
  return course;
}

namespace {
// The members of `train list`'s JSON (docs/training.md), in its order.
const json::Fields<Exercise> kExerciseFields = {TELENANO_JSON_MEMBERS(
    Exercise, id, title, skill, instructions, pass_criteria, proficiency, proficiency_passes)};
const json::Fields<ExerciseLevel> kLevelFields = {TELENANO_JSON_MEMBERS(ExerciseLevel, level, preset)};
const json::Fields<ExerciseLevel> kLevelScalingFields = {
    TELENANO_JSON_MEMBERS(ExerciseLevel, alpha_p, alpha_f, time_limit_s, link_delay_s)};
}  // namespace

json::Value course_to_json(const Course& course) {
  json::Array exercises;
  for (const Exercise& e : course.exercises) {
    json::Value x = json::object(e, kExerciseFields);
    json::Array levels;
    for (const ExerciseLevel& L : e.levels) {
      json::Value l = json::object(L, kLevelFields);
      if (!L.overrides.empty()) l["set"] = L.overrides;
      json::put(l, L, kLevelScalingFields);
      auto put = [&](const char* key, double v) {
        if (v > 0) l[key] = v;
      };
      put("target_gap_m", L.target_gap_m), put("target_depth_m", L.target_depth_m), put("tolerance_m", L.tolerance_m);
      put("target_force_N", L.target_force_N), put("force_tolerance_N", L.force_tolerance_N), put("hold_s", L.hold_s);
      put("target_radius_m", L.target_radius_m);
      if (e.kind == ExerciseKind::discriminate) {
        l["judge"] = L.judge;
        l["regions"] = int(std::max(L.region_moduli_Pa.size(), L.region_work_J_per_m2.size()));
      }
      if (!L.particles.empty()) l["particles"] = int(L.particles.size());
      put("guidance_wall_stiffness_N_per_m", L.guidance_wall_stiffness_N_per_m);
      put("guidance_force_N", L.guidance_force_N);
      levels.push_back(std::move(l));
    }
    x["levels"] = std::move(levels);
    exercises.push_back(std::move(x));
  }
  json::Value out;
  out["exercises"] = std::move(exercises);
  return out;
}

}  // namespace telenano::training
