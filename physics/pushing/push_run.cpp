// Whole pushes, their behaviour and the planner's prediction (physics/pushing/push_run.hpp).
#include "physics/pushing/push_run.hpp"

#include <chrono>
#include <cmath>

namespace telenano::physics {

const char* push_behaviour_name(PushBehaviour b) {
  switch (b) {
    case PushBehaviour::sliding: return "sliding";
    case PushBehaviour::stick_slip: return "stick-slip";
    case PushBehaviour::rolling: return "rolling";
    case PushBehaviour::stuck: return "stuck";
  }
  return "stuck";
}

PushMotion classify_motion(const PushModel& m, const PushState& s) {
  PushMotion r;
  const PushSample o = observe(m, s);
  r.pushed_m = o.pushed_m;
  r.rolled_m = m.particle_radius_m * std::abs(s.theta_rad);
  r.substrate_restarts = std::max(0, s.substrate.stick_to_slip - 1);
  r.tip_restarts = std::max(0, s.tip.stick_to_slip - 1);
  if (s.shear == ShearKind::none || std::abs(r.pushed_m) < 0.1 * std::abs(s.stage_m))
    r.behaviour = PushBehaviour::stuck;
  else if (r.rolled_m > 0.5 * std::abs(r.pushed_m))
    r.behaviour = PushBehaviour::rolling;
  else if (r.substrate_restarts >= 3)
    r.behaviour = PushBehaviour::stick_slip;
  else
    r.behaviour = PushBehaviour::sliding;
  return r;
}

PushRun run_push(const PushModel& m, const PushRunOptions& o) {
  PushRun run;
  const double v = o.speed_m_per_s > 0 ? o.speed_m_per_s : m.speed_m_per_s;
  const double step = o.sample_step_m > 0 ? o.sample_step_m : o.distance_m / 4000.0;
  const long n = std::max(1L, long(std::ceil(o.distance_m / step - 1e-9)));
  PushState s = o.direction_rad ? initial_push_state(m, *o.direction_rad) : initial_push_state(m);
  const auto t0 = std::chrono::steady_clock::now();
  if (o.record) {
    run.history.reserve(std::size_t(n) + 1);
    run.history.push_back(observe(m, s));
  }
  for (long i = 0; i < n; ++i) {
    // The clock the simulator keeps (clock_target_s) absorbs slip events
    // that end past a row: ask for the row's time, not its stage position.
    const double target = std::min(o.distance_m, double(i + 1) * step);
    step_push(m, s, target / v - s.clock_target_s, v);
    if (o.record) run.history.push_back(observe(m, s));
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.motion = classify_motion(m, s);
  run.final_state = s;
  return run;
}

PushPrediction predict_push(const PushModel& m, const Vec2& start, const Vec2& direction, double distance,
                            double cantilever_angle_rad) {
  const double norm = direction.norm();
  const Vec2 d = norm > 0 ? Vec2(direction / norm) : Vec2(0, 1);
  PushRunOptions o;
  o.distance_m = distance;
  o.record = false;
  o.sample_step_m = distance;
  o.direction_rad = push_direction_rad(d, cantilever_angle_rad);
  const PushRun run = run_push(m, o);
  PushPrediction p;
  p.displacement_m = run.motion.pushed_m;
  p.behaviour = run.motion.behaviour;
  p.shear_point_m = run.final_state.shear_stage_m;
  // pushed_m along the push, the lateral drift beside it.
  const PushSample last = observe(m, run.final_state);
  p.final_xy_m = start + p.displacement_m * d + last.particle_lateral_m * push_lateral_on_sample(d);
  return p;
}

}  // namespace telenano::physics
