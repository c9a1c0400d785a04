// Force-controlled pushing with the H_xy estimate (physics/pushing/push_force_control.hpp).
#include "physics/pushing/push_force_control.hpp"

#include <algorithm>
#include <cmath>

#include "physics/pushing/push_run.hpp"

namespace telenano::physics {

HxyEstimator::HxyEstimator(double settle_m, double drop_fraction, double noise_m)
    : settle_(settle_m), drop_fraction_(drop_fraction), noise_(noise_m) {}

double HxyEstimator::update(double t, double stage, double zeta) {
  if (!started_) {
    started_ = true;
    zeta0_ = zeta;
  }
  if (!sheared_) {
    const double d = std::abs(zeta - zeta0_);
    if (d > best_) best_ = d, t_best_ = t, stage_best_ = stage;
    // The peak has passed when the deflection has fallen well below it.
    if (best_ > 0 && d < best_ - std::max(drop_fraction_ * best_, 3.0 * noise_)) {
      sheared_ = true;
      t_star_ = t_best_;
      stage_star_ = stage_best_;
    }
  }
  return sheared_ ? settle_ : stage;  // Eq. 7.13
}

double settling_offset_m(const PushModel& m, double distance) {
  PushRunOptions o;
  o.distance_m = distance;
  o.sample_step_m = distance / 400.0;
  const PushRun run = run_push(m, o);
  double s = 0;
  const std::size_t from = run.history.size() / 2;
  for (std::size_t i = from; i < run.history.size(); ++i) s += run.history[i].particle_y_m;
  return s / double(run.history.size() - from);
}

ForceControlledPushResult force_controlled_push(const PushModel& m, const ForceControlledPushOptions& o) {
  ForceControlledPushResult r;
  const double v = o.speed_m_per_s > 0 ? o.speed_m_per_s : m.speed_m_per_s;
  const double settle = settling_offset_m(m);
  HxyEstimator hxy(settle);
  PushState s = initial_push_state(m);
  const double max_travel = 10.0 * o.target_m + 1e-6;
  for (long i = 0; i < 100000000L; ++i) {
    const PushSample obs = observe(m, s);
    const double estimate = hxy.update(obs.time_s, obs.stage_m, obs.zeta_z_m);
    if (o.saturation_m > 0 && std::abs(obs.zeta_z_m) >= o.saturation_m) {
      r.stopped_on_saturation = true;
      break;
    }
    if (obs.stage_m - estimate >= o.target_m || obs.stage_m >= max_travel) break;
    // The last step is cut so the stage stops where the estimate reaches the target.
    const double to_go = hxy.sheared() ? o.target_m - (obs.stage_m - estimate) : o.sample_interval_s * v;
    const double dt = std::min(o.sample_interval_s, std::max(to_go, 0.0) / v);
    if (!(dt > 0)) break;
    step_push(m, s, dt, v);
  }
  const PushSample end = observe(m, s);
  r.stage_travel_m = end.stage_m;
  r.true_displacement_m = end.pushed_m;
  r.estimated_displacement_m = end.stage_m - (hxy.sheared() ? settle : end.stage_m);
  r.error_m = r.true_displacement_m - o.target_m;
  r.t_star_s = hxy.t_star_s();
  r.sheared = hxy.sheared();
  return r;
}

}  // namespace telenano::physics
