#include "physics/pushing/push_predictor.hpp"

#include <cmath>

namespace telenano::physics {

PushPredictor::PushPredictor(const PushModel& model, double settle_m, double noise_m, double cantilever_angle_rad)
    : model_(&model),
      settle_m_(settle_m),
      noise_m_(noise_m),
      cantilever_angle_rad_(cantilever_angle_rad),
      hxy_(settle_m, 0.1, noise_m) {}

void PushPredictor::start(const Eigen::Vector2d& start_m, const Eigen::Vector2d& direction) noexcept {
  const double n = direction.norm();
  direction_ = n > 0 ? Eigen::Vector2d(direction / n) : Eigen::Vector2d(1, 0);
  state_ = initial_push_state(*model_, push_direction_rad(direction_, cantilever_angle_rad_));
  hxy_ = HxyEstimator(settle_m_, 0.1, noise_m_);
  start_m_ = start_m;
  time_s_ = travel_m_ = hxy_lab_m_ = measured_zeta_ = 0;
  started_ = true;
}

void PushPredictor::update(double dt_s, double stage_travel_m, double measured_zeta_z_m) noexcept {
  if (!started_ || !(dt_s > 0) || !std::isfinite(stage_travel_m) || !std::isfinite(measured_zeta_z_m)) return;
  // Step the model with the stage motion measured over dt (signed).
  const double velocity = (stage_travel_m - state_.stage_m) / dt_s;
  step_push(*model_, state_, dt_s, velocity);
  time_s_ += dt_s;
  travel_m_ = stage_travel_m;
  measured_zeta_ = measured_zeta_z_m;
  hxy_lab_m_ = hxy_.update(time_s_, stage_travel_m, measured_zeta_z_m);  // Eq. 7.13
}

double PushPredictor::model_pushed_m() const noexcept {
  return started_ ? observe(*model_, state_).pushed_m : 0.0;
}

double PushPredictor::hxy_pushed_m() const noexcept { return started_ ? travel_m_ - hxy_lab_m_ : 0.0; }

double PushPredictor::model_zeta_z_m() const noexcept { return started_ ? observe(*model_, state_).zeta_z_m : 0.0; }

// Along the push and the model's drift beside it.
Eigen::Vector2d PushPredictor::model_position_m() const noexcept {
  const double lateral = started_ ? observe(*model_, state_).particle_lateral_m : 0.0;
  return start_m_ + model_pushed_m() * direction_ + lateral * push_lateral_on_sample(direction_);
}

Eigen::Vector2d PushPredictor::hxy_position_m() const noexcept { return start_m_ + hxy_pushed_m() * direction_; }

}  // namespace telenano::physics
