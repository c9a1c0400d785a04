#include "app/taskserve/task_rig_request.hpp"

#include <cmath>
#include <cstdio>

#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

namespace telenano::taskserve {

using Eigen::Vector2d;

namespace {

constexpr std::size_t kMaxParticles = 1000;

json::Value pair(double a, double b) { return json::Array{json::Value(a), json::Value(b)}; }

const json::Value& member(const json::Value& o, const char* key) {
  const json::Value* v = o.find(key);
  if (!v) throw InputError(std::string("task rig request: '") + key + "' is missing");
  return *v;
}

std::vector<double> numbers(const json::Value& v, std::size_t n, const char* key) {
  if (!v.is_array() || v.as_array().size() != n)
    throw InputError(std::string("task rig request: '") + key + "' must be " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json::Value& x : v.as_array()) {
    if (!x.is_number() || !std::isfinite(x.as_number()))
      throw InputError(std::string("task rig request: '") + key + "' must hold finite numbers");
    out.push_back(x.as_number());
  }
  return out;
}

std::string text(const json::Value& o, const char* key) {
  const json::Value* v = o.find(key);
  if (!v || v->is_null()) return {};
  if (!v->is_string()) throw InputError(std::string("task rig request: '") + key + "' must be text");
  return v->as_string();
}

}  // namespace

std::string seed_text(std::uint64_t seed) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(seed));
  return b;
}

std::uint64_t parse_seed(const json::Value* v, const char* what) {
  if (!v || !v->is_string() || v->as_string().empty() || v->as_string().size() > 16 ||
      v->as_string().find_first_not_of("0123456789abcdef") != std::string::npos)
    throw InputError(std::string(what) + ": the seed must be 1 to 16 hex digits");
  return std::stoull(v->as_string(), nullptr, 16);
}

json::Value task_rig_request(const tasks::AssemblySetup& setup, const TaskRigNames& names) {
  const tasks::VirtualRigConfig c = tasks::rig_config_of(setup);
  json::Value r;
  r["preset"] = names.preset;
  r["set"] = names.set;
  r["rig_set"] = names.rig_set;
  json::Array ps;
  for (const tasks::RigParticle& p : c.particles)
    ps.push_back(json::Array{json::Value(p.center_m.x()), json::Value(p.center_m.y()), json::Value(p.radius_m)});
  r["particles"] = ps;
  r["substrate"] = json::Array{json::Value(c.substrate.a), json::Value(c.substrate.bx), json::Value(c.substrate.by)};
  r["tip_over_sample_m"] = pair(c.tip_over_sample_m.x(), c.tip_over_sample_m.y());
  r["camera_rad"] = pair(setup.camera.frame.phi_rad, setup.camera.frame.gamma_rad);
  r["seed"] = seed_text(setup.seed);
  json::Value simulator;
  simulator["task_rig"] = r;
  return simulator;
}

bool is_task_rig_request(const json::Value& simulator) {
  return simulator.is_object() && simulator.find("task_rig") != nullptr;
}

TaskRigRequest parse_task_rig_request(const json::Value& simulator) {
  if (!is_task_rig_request(simulator))
    throw InputError("this slave serves the task rig: the master must ask for one (telenano assemble --slave net://)");
  const json::Value& r = member(simulator, "task_rig");
  if (!r.is_object()) throw InputError("task rig request: 'task_rig' must be an object");
  TaskRigRequest out;
  // The nominal set by name (the master's default), the rig's true set over it.
  std::string preset = text(r, "preset");
  if (preset.empty()) preset = "thesis-7.5.4";
  physics::ParamOverrides o;
  if (const std::string set = text(r, "set"); !set.empty()) o = physics::parse_overrides(set, "the master's --set");
  if (const std::string rig = text(r, "rig_set"); !rig.empty())
    for (auto& x : physics::parse_overrides(rig, "the master's --rig-set")) o.push_back(x);
  out.rig.params = physics::load_params(edge::preset_path(preset), o);
  const json::Value& ps = member(r, "particles");
  if (!ps.is_array() || ps.as_array().size() > kMaxParticles)
    throw InputError("task rig request: 'particles' must be a list of at most " + std::to_string(kMaxParticles));
  for (const json::Value& p : ps.as_array()) {
    const std::vector<double> v = numbers(p, 3, "particles");
    if (!(v[2] > 0)) throw InputError("task rig request: a particle's radius must be > 0");
    out.rig.particles.push_back({Vector2d(v[0], v[1]), v[2]});
  }
  const std::vector<double> plane = numbers(member(r, "substrate"), 3, "substrate");
  out.rig.substrate = {plane[0], plane[1], plane[2]};
  const std::vector<double> tip = numbers(member(r, "tip_over_sample_m"), 2, "tip_over_sample_m");
  out.rig.tip_over_sample_m = Vector2d(tip[0], tip[1]);
  out.rig.start_height_m = 4e-6;  // as rig_config_of
  const std::vector<double> cam = numbers(member(r, "camera_rad"), 2, "camera_rad");
  constexpr double kDeg = 180 / 3.14159265358979323846;
  out.camera = vision::thesis_camera(cam[0] * kDeg, cam[1] * kDeg);  // the master's, to an ulp
  out.rig.cantilever_angle_deg = out.camera.cantilever_angle_deg;
  out.seed = parse_seed(r.find("seed"), "task rig request");
  out.rig.seed = out.seed;
  return out;
}

}  // namespace telenano::taskserve
