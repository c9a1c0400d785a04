#include "app/training/exercise_slaves.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::training {

using Eigen::Vector2d;
using Eigen::Vector3d;

// ------------------------------------------------------------ ReplaceableSlave
ReplaceableSlave::ReplaceableSlave(std::unique_ptr<haptics::NanoSimulatorSlave> inner) : inner_(std::move(inner)) {
  update_specs();
}

void ReplaceableSlave::update_specs() {
  specs_ = inner_->specs();
  specs_.z_min_m += offset_m_, specs_.z_max_m += offset_m_;
}

haptics::SlaveSample ReplaceableSlave::read() noexcept {
  haptics::SlaveSample s = inner_->read();
  s.z_m += offset_m_;
  return s;
}

haptics::SlaveTruth ReplaceableSlave::truth() const noexcept {
  haptics::SlaveTruth t = inner_->truth();
  t.stage_z_m += offset_m_;
  return t;
}

void ReplaceableSlave::replace(std::unique_ptr<haptics::NanoSimulatorSlave> inner) {
  const double stage = inner_->stage_position_m() + offset_m_;
  inner_ = std::move(inner);
  offset_m_ = stage - inner_->stage_position_m();
  update_specs();
}

// ------------------------------------------------------------ PushAxisSlave
namespace {
constexpr double kStep_s = 1e-3;  // the automatic moves' step
}

PushAxisSlave::PushAxisSlave(const tasks::VirtualRigConfig& config, const tasks::TaskSettings& settings)
    : rig_(std::make_unique<tasks::VirtualTaskRig>(config)), settings_(settings) {
  k_c_ = config.params.cantilever.stiffness_N_per_m;
  S_ = config.params.electronics.sensitivity_m_per_V;
  specs_.name = "task rig (push axis)";
  specs_.z_min_m = -20e-6, specs_.z_max_m = 20e-6;
  specs_.position_resolution_m = config.params.stage.sensor_resolution_m;
  specs_.k_c_N_per_m = k_c_;
  specs_.S_m_per_V = S_;
  specs_.deflection_limit_V = rig_->saturation_V();
  specs_.force_resolution_N = rig_->noise_pp_V() * k_c_ * S_;
  run_until_parked(rig_->stage_true_m());
  const Vector3d stage = rig_->read().stage_m;
  origin_m_ = Vector2d(stage.x(), stage.y());
  read_out();
}

// T1 from `from`, then the free deflection's baseline; returns the time taken.
double PushAxisSlave::run_until_parked(const Vector3d& from) {
  tasks::ParkTask park;
  park.start(from, settings_);
  Vector3d ref = from;
  double t = 0;
  while (!park.finished()) {
    ref = park.tick(kStep_s, rig_->read());
    rig_->step(kStep_s, ref);
    t += kStep_s;
    if (t > 60) break;
  }
  if (!park.finished() || park.failed()) throw InputError("push exercise: T1 found no surface under the tip");
  park_z_m_ = park.parked_z_m();
  // Settle, then the free deflection's baseline.
  double sum = 0;
  const int n = int(std::lround(std::max(settings_.settle_s, settings_.baseline_s) / kStep_s));
  for (int i = 0; i < n; ++i) {
    rig_->step(kStep_s, Vector3d(ref.x(), ref.y(), park_z_m_));
    sum += rig_->read().deflection_V;
  }
  V0_ = n > 0 ? sum / n : rig_->read().deflection_V;
  return t + n * kStep_s;
}

double PushAxisSlave::begin_leg(int index, const Vector2d& target, double standoff_m, double travel_now_m) {
  const auto& particles = rig_->particles();
  if (index < 0 || std::size_t(index) >= particles.size()) throw InputError("push exercise: no such particle");
  particle_ = index;
  target_m_ = target;
  const tasks::RigParticle& p = particles[std::size_t(index)];
  const Vector2d d = target - p.center_m;
  if (!(d.norm() > 0)) throw InputError("push exercise: the particle is already at its target");
  direction_ = d / d.norm();
  const double tip_radius = rig_->config().params.tip.radius_m;
  const Vector2d q_start = p.center_m - direction_ * (p.radius_m + tip_radius + standoff_m);
  // The stage position that puts the tip over q_start.
  const Vector2d X = rig_->config().stage_center_m + rig_->config().tip_over_sample_m - q_start;
  const Vector3d now = rig_->stage_true_m();
  const double lift = 3 * p.radius_m;
  double t = 0;
  auto ramp_to = [&](const Vector3d& from, const Vector3d& to, double speed) {
    tasks::Ramp ramp;
    ramp.start(from, to, speed);
    while (!ramp.arrived()) {
      rig_->step(kStep_s, ramp.advance(kStep_s));
      t += kStep_s;
    }
  };
  if ((Vector2d(now.x(), now.y()) - X).norm() > 10e-9) {  // already there: no move
    const Vector3d up(now.x(), now.y(), park_z_m_ - lift), over(X.x(), X.y(), park_z_m_ - lift);
    ramp_to(Vector3d(now.x(), now.y(), park_z_m_), up, settings_.retract_speed_m_per_s);
    ramp_to(up, over, settings_.move_speed_m_per_s);
    t += run_until_parked(over);
  }
  const Vector3d stage = rig_->read().stage_m;
  origin_m_ = Vector2d(stage.x(), stage.y()) + travel_now_m * direction_;
  travel_ref_m_ = travel_now_m;
  read_out();
  return t;
}

double PushAxisSlave::travel_true_m() const noexcept {
  const Vector3d s = rig_->stage_true_m();
  return (origin_m_ - Vector2d(s.x(), s.y())).dot(direction_);
}

Vector3d PushAxisSlave::reference_for(double travel) const noexcept {
  const Vector2d xy = origin_m_ - travel * direction_;
  return Vector3d(xy.x(), xy.y(), park_z_m_);
}

void PushAxisSlave::read_out() noexcept {
  const tasks::TaskRigReading r = rig_->read();
  sample_.z_m = (origin_m_ - Vector2d(r.stage_m.x(), r.stage_m.y())).dot(direction_);
  sample_.deflection_V = r.deflection_V - V0_;
  sample_.force_N = k_c_ * S_ * sample_.deflection_V;
  sample_.deflection_saturated = r.saturated;
}

void PushAxisSlave::advance(double, double dt_s) noexcept {
  rig_->step(dt_s, reference_for(travel_ref_m_));
  read_out();
}

double PushAxisSlave::remaining_m() const noexcept {
  return (target_m_ - rig_->particles()[std::size_t(particle_)].center_m).dot(direction_);
}

double PushAxisSlave::distance_to_target_m() const noexcept {
  return (target_m_ - rig_->particles()[std::size_t(particle_)].center_m).norm();
}

haptics::SlaveTruth PushAxisSlave::truth() const noexcept {
  haptics::SlaveTruth t;
  const tasks::RigParticle& p = rig_->particles()[std::size_t(particle_)];
  const Vector2d q = rig_->tip_over_sample_m();
  // Gap: the tip's distance to the particle's surface in the plane.
  t.gap_m = (p.center_m - q).norm() - p.radius_m - rig_->config().params.tip.radius_m;
  t.contact = rig_->contact().particle >= 0;
  t.force_N = sample_.force_N;
  t.deflection_m = S_ * sample_.deflection_V;
  t.tip_x_m = q.x(), t.tip_y_m = q.y();
  t.stage_z_m = travel_true_m();
  return t;
}

}  // namespace telenano::training
