#include "app/tasks/push_tasks.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"
#include "physics/pushing/push_run.hpp"

namespace telenano::tasks {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

Vector2d xy(const Vector3d& v) { return Vector2d(v.x(), v.y()); }

bool is_saturated(const TaskRigReading& r, const TaskSettings& s) {
  return r.saturated || std::abs(r.deflection_V) >= 0.999 * s.saturation_V;
}

double touch_threshold(const TaskSettings& s) {
  return s.touch_threshold_V > 0 ? s.touch_threshold_V : std::max(s.noise_pp_V, 1e-3);
}

}  // namespace

TaskSettings task_settings_for(const physics::Params& p, const physics::PushModel& m) {
  TaskSettings s;
  s.scale_m_per_V = p.electronics.sensitivity_m_per_V;
  s.noise_pp_V = p.electronics.noise_pp_V;
  s.saturation_V = p.electronics.saturation_V;
  s.park_height_m = m.particle_radius_m;
  if (!(m.speed_m_per_s > 0)) throw InputError("push tasks: push_speed_m_per_s must be > 0 (a push at rest never ends)");
  s.push_speed_m_per_s = m.speed_m_per_s;
  physics::PushRunOptions o;
  o.distance_m = 0.6e-6;
  o.sample_step_m = o.distance_m / 400.0;
  const physics::PushRun run = physics::run_push(m, o);
  double peak = 0, settle = 0;
  const std::size_t half = run.history.size() / 2;
  for (std::size_t i = 0; i < run.history.size(); ++i) {
    peak = std::max(peak, std::abs(run.history[i].zeta_z_m));
    if (i >= half) settle += run.history[i].particle_y_m;
  }
  s.hxy_settle_m = run.history.size() > half ? settle / double(run.history.size() - half) : 0.0;
  s.particle_threshold_V = std::max(0.5 * peak / s.scale_m_per_V, 2.0 * s.noise_pp_V);
  return s;
}

// ------------------------------------------------------------------ Ramp
void Ramp::start(const Vector3d& from, const Vector3d& to, double speed) noexcept {
  from_ = from;
  to_ = to;
  t_ = 0;
  const double d = (to - from).norm();
  duration_ = speed > 0 ? d / speed : 0.0;
}

Vector3d Ramp::now() const noexcept {
  if (!(duration_ > 0) || t_ >= duration_) return to_;
  return from_ + (to_ - from_) * (t_ / duration_);
}

Vector3d Ramp::advance(double dt) noexcept {
  t_ += dt;
  return now();
}

double parked_z_at(const TaskSettings& s, double parked_z, const Vector2d& parked_at, const Vector2d& stage_xy) {
  if (!s.tilt) return parked_z;
  // The tip moves over the sample by -(stage move); a surface that rises by
  // dh under it needs the z stage (toward the sample) dh less.
  const Vector2d tip_move = -(stage_xy - parked_at);
  return parked_z - s.tilt->height_change_m(tip_move.x(), tip_move.y());
}

// ------------------------------------------------------------------ T1
void ParkTask::start(const Vector3d& ref, const TaskSettings& s) noexcept {
  s_ = s;
  ref_ = ref;
  phase_ = Phase::baseline;
  t_ = v0_sum_ = hold_sum_ = travelled_ = 0;
  n_ = 0;
  saturated_ = false;
}

Vector3d ParkTask::tick(double dt, const TaskRigReading& r) noexcept {
  t_ += dt;
  switch (phase_) {
    case Phase::baseline:
      v0_sum_ += r.deflection_V, ++n_;
      if (t_ >= s_.baseline_s) {
        v0_ = v0_sum_ / n_;
        phase_ = Phase::approach;
      }
      break;
    case Phase::approach: {
      // Contact when the deflection has risen by zeta_set (repulsive), or saturated.
      if (r.deflection_V - v0_ >= s_.surface_threshold_V || is_saturated(r, s_)) {
        saturated_ = is_saturated(r, s_);
        contact_z_ = ref_.z();
        phase_ = Phase::hold;
        t_ = hold_sum_ = 0;
        n_ = 0;
        break;
      }
      const double dz = s_.approach_speed_m_per_s * dt;
      ref_.z() += dz;
      travelled_ += dz;
      if (travelled_ > s_.max_approach_m) phase_ = Phase::failed;
      break;
    }
    case Phase::hold:
      // The stage stops; the deflection it holds at rest (second half of the settling).
      if (t_ >= 0.5 * s_.settle_s) hold_sum_ += r.deflection_V, ++n_;
      if (t_ >= s_.settle_s) {
        held_zeta_ = n_ > 0 ? s_.scale_m_per_V * (hold_sum_ / n_ - v0_) : 0.0;
        const double back = s_.park_height_m + (s_.retract_adds_deflection ? std::max(held_zeta_, 0.0) : 0.0);
        parked_z_ = contact_z_ - back;  // z = z_final - h_set (Sec. 7.5.2), plus the held deflection
        ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), parked_z_), s_.retract_speed_m_per_s);
        phase_ = Phase::retract;
      }
      break;
    case Phase::retract:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) phase_ = Phase::settle, t_ = 0;
      break;
    case Phase::settle:
      if (t_ >= s_.settle_s) phase_ = Phase::done;
      break;
    case Phase::done:
    case Phase::failed:
      break;
  }
  return ref_;
}

// ------------------------------------------------------------------ T2
void MoveTask::start(const Vector3d& ref, const Vector2d& delta, const TaskSettings& s, double speed) noexcept {
  s_ = s;
  start_ = ref;
  const Vector3d to(ref.x() + delta.x(), ref.y() + delta.y(), ref.z());
  ramp_.start(ref, to, speed > 0 ? speed : s.move_speed_m_per_s);
  settle_left_ = s.settle_s;
  done_ = false;
}

Vector3d MoveTask::tick(double dt, const TaskRigReading&) noexcept {
  Vector3d ref = ramp_.now();
  if (!done_) {
    ref = ramp_.advance(dt);
    if (ramp_.arrived()) {
      settle_left_ -= dt;
      if (settle_left_ <= 0) done_ = true;
    }
  }
  ref.z() = parked_z_at(s_, start_.z(), xy(start_), xy(ref));
  return ref;
}

// ------------------------------------------------------------------ T3
void PushTask::start(const PushTaskInput& in, const TaskSettings& s, const Vector3d& ref,
                     physics::PushPredictor* predictor) {
  in_ = in;
  s_ = s;
  predictor_ = predictor;
  result_ = PushTaskResult{};
  // Steps 1-3: the geometry (Eq. 7.16, 7.17).
  result_.geometry = tasks::push_task_geometry(in.tip_M_m, in.particle_O_m, in.target_T_m, in.tip_radius_m,
                                                 in.particle_radius_m);
  result_.approach_stage_m = in.frozen_stage_m + (result_.geometry.approach_point_m - in.particle_O_m);
  park_xy_ = in.parked_at_m;
  park_z_ = in.parked_z_m;
  lift_m_ = 3 * in.particle_radius_m;  // Step 4
  ref_ = ref;
  hxy_ = physics::HxyEstimator(s.hxy_settle_m, 0.1, 0.5 * s.scale_m_per_V * s.noise_pp_V);
  touched_ = false;
  time_since_touch_ = 0;
  // Step 4: lift 3 R_a above the parking height.
  ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), park_z(xy(ref_)) - lift_m_), s.retract_speed_m_per_s);
  phase_ = Phase::lift;
}

double PushTask::park_z(const Vector2d& at) const noexcept { return parked_z_at(s_, park_z_, park_xy_, at); }

void PushTask::fail(const char* why) noexcept {
  result_.failure = why;
  phase_ = Phase::failed;
}

int PushTask::step() const noexcept {
  switch (phase_) {
    case Phase::lift: return 4;
    case Phase::to_approach: return 5;
    case Phase::lower: return 6;
    case Phase::repark: return 7;
    case Phase::baseline:
    case Phase::seek: return 8;
    case Phase::push: return 10;
    case Phase::lift_end:
    case Phase::back:
    case Phase::settle: return 11;
    case Phase::done:
    case Phase::failed: return 12;
  }
  return 12;
}

const char* PushTask::phase_name() const noexcept {
  switch (phase_) {
    case Phase::lift: return "lift";
    case Phase::to_approach: return "to approach point";
    case Phase::lower: return "lower";
    case Phase::repark: return "re-park (T1)";
    case Phase::baseline: return "baseline";
    case Phase::seek: return "find contact";
    case Phase::push: return "push";
    case Phase::lift_end: return "lift";
    case Phase::back: return "back to frame";
    case Phase::settle: return "settle";
    case Phase::done: return "done";
    case Phase::failed: return "failed";
  }
  return "";
}

// Live data during Steps 8-10: first touch, H_xy, predictor.
void PushTask::follow_live(double dt, const TaskRigReading& r) noexcept {
  const double dv = r.deflection_V - v0_;
  result_.peak_deflection_V = std::max(result_.peak_deflection_V, dv);
  const Vector2d dir = result_.geometry.direction;
  if (!touched_) {
    if (dv < touch_threshold(s_)) {
      last_free_ = xy(ref_);
      return;
    }
    touched_ = true;
    result_.touch_stage_m = last_free_;
    time_since_touch_ = 0;
    if (predictor_) predictor_->start(in_.particle_O_m, dir);
  }
  time_since_touch_ += dt;
  const double travel = (xy(ref_) - result_.touch_stage_m).dot(-dir);
  const double zeta = s_.scale_m_per_V * dv;
  const double lab = hxy_.update(time_since_touch_, travel, zeta);  // Eq. 7.13
  result_.hxy_sheared = hxy_.sheared();
  result_.estimated_displacement_m = travel - lab;
  result_.push_travel_m = travel;
  if (predictor_) predictor_->update(dt, travel, zeta);
}

Vector3d PushTask::tick(double dt, const TaskRigReading& r) noexcept {
  t_ += dt;
  const Vector2d dir = result_.geometry.direction;
  switch (phase_) {
    case Phase::lift:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) {
        // Step 5: from O to P' (the stage carries the particle there).
        ramp_.start(ref_, Vector3d(result_.approach_stage_m.x(), result_.approach_stage_m.y(), ref_.z()),
                    s_.move_speed_m_per_s);
        phase_ = Phase::to_approach;
      }
      break;
    case Phase::to_approach:
      ref_ = ramp_.advance(dt);
      ref_.z() = park_z(xy(ref_)) - lift_m_;
      if (ramp_.arrived()) {
        // Step 6: back down to the parking height.
        ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), park_z(xy(ref_))), s_.retract_speed_m_per_s);
        phase_ = Phase::lower;
      }
      break;
    case Phase::lower:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) {
        if (s_.repark_each_push) {
          park_.start(ref_, s_);  // Step 7: T1 again
          phase_ = Phase::repark;
        } else {
          phase_ = Phase::baseline, t_ = v0_sum_ = 0, n_ = 0;
        }
      }
      break;
    case Phase::repark:
      ref_ = park_.tick(dt, r);
      if (park_.failed()) {
        fail("T1 found no surface at the approach point");
        break;
      }
      if (park_.finished()) {
        park_z_ = park_.parked_z_m();
        park_xy_ = xy(ref_);
        phase_ = Phase::baseline, t_ = v0_sum_ = 0, n_ = 0;
      }
      break;
    case Phase::baseline:
      v0_sum_ += r.deflection_V, ++n_;
      if (t_ >= s_.baseline_s) {
        v0_ = v0_sum_ / n_;
        last_free_ = xy(ref_);
        // Step 8: from P' toward M, at most R - R_t past the nominal contact.
        const double reach = result_.geometry.approach_radius_m + in_.particle_radius_m;
        const Vector2d end = xy(ref_) - reach * dir;
        ramp_.start(ref_, Vector3d(end.x(), end.y(), ref_.z()), s_.push_speed_m_per_s);
        phase_ = Phase::seek;
      }
      break;
    case Phase::seek: {
      follow_live(dt, r);
      if (is_saturated(r, s_)) {
        result_.stopped_on_saturation = true;
        result_.end_stage_m = xy(ref_);
        ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), ref_.z() - lift_m_), s_.retract_speed_m_per_s);
        phase_ = Phase::lift_end;
        break;
      }
      if (r.deflection_V - v0_ >= s_.particle_threshold_V) {
        result_.contact_found = true;
        result_.contact_stage_m = xy(ref_);  // P
        // Step 9: S (Eq. 7.18); with H_xy the ramp may go on past S until
        // the estimate says the particle has travelled dL.
        const Vector2d s_point = tasks::push_end_point(result_.geometry, result_.contact_stage_m);
        end_point_S_m_ = s_point;
        const double extra = s_.control == PushControl::hxy ? 0.5 * result_.geometry.length_m + 1e-6 : 0.0;
        const Vector2d end = s_point - extra * dir;
        ramp_.start(ref_, Vector3d(end.x(), end.y(), ref_.z()), s_.push_speed_m_per_s);
        phase_ = Phase::push;
        break;
      }
      ref_ = ramp_.advance(dt);
      ref_.z() = park_z(xy(ref_));
      if (ramp_.arrived()) fail("no contact with the particle (Step 8): it is not where the image showed it");
      break;
    }
    case Phase::push: {
      // Step 10: from P to S, stopping on saturation (Sec. 7.5.4).
      follow_live(dt, r);
      bool stop = false;
      if (is_saturated(r, s_)) result_.stopped_on_saturation = stop = true;
      if (s_.control == PushControl::hxy && hxy_.sheared() &&
          result_.estimated_displacement_m >= result_.geometry.length_m)
        stop = true;
      // The ramp runs past S only for H_xy to stop it: without a shear seen
      // (a particle that rolled, a peak lost in the noise) its estimate is
      // the stage's travel, so stop at S as open control does.
      if (s_.control == PushControl::hxy && !hxy_.sheared() && (xy(ref_) - end_point_S_m_).dot(-dir) >= 0)
        result_.stopped_at_end_point = stop = true;
      if (!stop) {
        ref_ = ramp_.advance(dt);
        ref_.z() = park_z(xy(ref_));
        stop = ramp_.arrived();
      }
      if (stop) {
        result_.end_stage_m = xy(ref_);
        // Step 11: lift, then back to the frozen frame.
        ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), ref_.z() - lift_m_), s_.retract_speed_m_per_s);
        phase_ = Phase::lift_end;
      }
      break;
    }
    case Phase::lift_end:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) {
        const Vector2d f = in_.frozen_stage_m;
        ramp_.start(ref_, Vector3d(f.x(), f.y(), park_z(f) - lift_m_), s_.move_speed_m_per_s);
        phase_ = Phase::back;
      }
      break;
    case Phase::back:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) phase_ = Phase::settle, t_ = 0;
      break;
    case Phase::settle:
      if (t_ >= s_.settle_s) phase_ = Phase::done;
      break;
    case Phase::done:
    case Phase::failed:
      break;
  }
  return ref_;
}

// ------------------------------------------------ contact-mode line
void ContactLineScan::start(const Vector3d& ref, const Vector2d& delta, int points, const TaskSettings& s,
                            double speed, double retract) {
  s_ = s;
  start_ = ref_ = ref;
  delta_ = delta;
  points_ = std::max(points, 2);
  speed_ = speed > 0 ? speed : 1e-6;
  retract_ = retract;
  s_m_.clear(), z_m_.clear(), xy_.clear();
  s_m_.reserve(std::size_t(points_) + 1), z_m_.reserve(std::size_t(points_) + 1), xy_.reserve(std::size_t(points_) + 1);
  TaskSettings park = s;
  park.park_height_m = 0;  // stay in contact: no retraction
  park.retract_adds_deflection = false;
  park_.start(ref, park);
  phase_ = Phase::park;
}

Vector3d ContactLineScan::tick(double dt, const TaskRigReading& r) noexcept {
  switch (phase_) {
    case Phase::park:
      ref_ = park_.tick(dt, r);
      if (park_.failed()) {
        phase_ = Phase::failed;
        break;
      }
      if (park_.finished()) {
        // Constant-deflection set point: what T1 held at contact.
        v_set_ = park_.baseline_V() + park_.held_deflection_m() / s_.scale_m_per_V;
        z_ = ref_.z();
        const Vector3d end(ref_.x() + delta_.x(), ref_.y() + delta_.y(), ref_.z());
        ramp_.start(ref_, end, speed_);
        start_ = ref_;
        spacing_ = delta_.norm() / double(points_ - 1);
        next_s_ = 0;
        t_ = 0;
        phase_ = Phase::scan;
      }
      break;
    case Phase::scan: {
      // Integral feedback on z holds the deflection (hard contact: dzeta/dz = 1);
      // the gain keeps the loop well below the stage's 25 ms settling.
      constexpr double kIntegral_per_s = 20.0;
      const double error_m = s_.scale_m_per_V * (r.deflection_V - v_set_);
      z_ -= kIntegral_per_s * error_m * dt;
      const Vector3d p = ramp_.advance(dt);
      ref_ = Vector3d(p.x(), p.y(), z_);
      const double along = (xy(ref_) - xy(start_)).norm();
      if (along + 1e-15 >= next_s_ && s_m_.size() < std::size_t(points_)) {
        // Surface height = -z + deflection error (up to a constant).
        s_m_.push_back(along);
        z_m_.push_back(-z_ + error_m);
        xy_.push_back(xy(ref_));
        next_s_ += spacing_;
      }
      if (ramp_.arrived() && s_m_.size() >= std::size_t(points_)) {
        ramp_.start(ref_, Vector3d(ref_.x(), ref_.y(), ref_.z() - retract_), s_.retract_speed_m_per_s);
        phase_ = Phase::retract;
      } else if (ramp_.arrived()) {
        t_ += dt;
        if (t_ > 1.0) phase_ = Phase::failed;
      }
      break;
    }
    case Phase::retract:
      ref_ = ramp_.advance(dt);
      if (ramp_.arrived()) phase_ = Phase::done;
      break;
    case Phase::done:
    case Phase::failed:
      break;
  }
  return ref_;
}

}  // namespace telenano::tasks
