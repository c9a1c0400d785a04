// The model-based predictive display of a push (thesis Sec. 8.2, future
// work: "the behaviour of the manipulated objects and manipulators can be
// animated by the real-time experimental data and physical model-based
// predictive display"). During a push the particle sits under the
// cantilever, out of the microscope's sight, and the AFM tip cannot image
// it; what the operator sees of it is this prediction, drawn live in the
// 3-D and OM views, until the post-push image shows where it really went.
//
// Two estimates of the particle position on the sample, both updated with
// the live data (stage travel along the push since contact, measured zeta_z):
//   model: the pushing simulator (physics/pushing/push_simulator.hpp) stepped with
//          the measured stage motion: where the nominal model says the
//          particle is (it also says what zeta_z it expects, so the
//          difference to the measured zeta_z shows the model going wrong);
//   H_xy:  Eq. 7.13 (physics/pushing/push_force_control.hpp): the particle rides on
//          the stage until the zeta_z peak, then sits at the model's
//          settling offset from the tip.
// update() allocates nothing and throws nothing (it runs in the loop).
#pragma once

#include <Eigen/Core>

#include "physics/pushing/push_force_control.hpp"
#include "physics/pushing/push_simulator.hpp"

namespace telenano::physics {

class PushPredictor {
 public:
  // `model` must outlive the predictor. settle_m: y° - y(0) (settling_offset_m).
  // cantilever_angle_rad: the beam on the sample (push_direction_rad).
  PushPredictor(const PushModel& model, double settle_m, double noise_m = 0.0, double cantilever_angle_rad = 0.0);

  // Contact: the particle at `start_m` on the sample, pushed along the unit
  // vector `direction` (sample frame); the model pushes at that direction's
  // phi to the cantilever (push_direction_rad).
  void start(const Eigen::Vector2d& start_m, const Eigen::Vector2d& direction) noexcept;
  // One sample of the live data. Before start() it does nothing.
  void update(double dt_s, double stage_travel_m, double measured_zeta_z_m) noexcept;

  bool started() const noexcept { return started_; }
  Eigen::Vector2d model_position_m() const noexcept;
  Eigen::Vector2d hxy_position_m() const noexcept;
  double model_pushed_m() const noexcept;   // along the push, on the sample
  double hxy_pushed_m() const noexcept;
  double model_zeta_z_m() const noexcept;   // what the model expects the sensor to read
  double zeta_residual_m() const noexcept { return measured_zeta_ - model_zeta_z_m(); }
  bool sheared() const noexcept { return hxy_.sheared(); }
  const PushState& state() const noexcept { return state_; }

 private:
  const PushModel* model_;
  double settle_m_, noise_m_, cantilever_angle_rad_;
  HxyEstimator hxy_;
  PushState state_;
  Eigen::Vector2d start_m_{0, 0}, direction_{1, 0};
  double time_s_ = 0, travel_m_ = 0, hxy_lab_m_ = 0, measured_zeta_ = 0;
  bool started_ = false;
};

}  // namespace telenano::physics
