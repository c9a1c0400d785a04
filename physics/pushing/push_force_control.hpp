// Force-controlled xy pushing (thesis Sec. 7.4, Fig. 7.4, Eq. 7.13): the
// stage pushes the particle against the tip (the stopper) while the only
// measurement is zeta_z; H_xy turns the stage position and zeta_z into the
// particle position:
//   (x, y) = (x_s, y_s)  while t <= t*   (the particle rides on the stage)
//   (x, y) = (x°, y°)    after t*        (held by the tip at its settling position)
// t* is the first shearing peak of zeta_z, detected on line when zeta_z has
// fallen clearly below its running extreme; (x°, y°) comes from the pushing
// model (Fig. 7.5), the mean position when the motion is periodic.
// Positions here are along the push in the lab (tip) frame, from the
// particle's position at contact; the planner maps them to the sample plane.
#pragma once

#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

class HxyEstimator {
 public:
  // settle_m: y° - y(0), the model's settling offset; drop_fraction: how far
  // below its running extreme zeta_z must fall to count as the peak.
  HxyEstimator(double settle_m, double drop_fraction = 0.1, double noise_m = 0.0);
  // One sample: time, stage travel since contact, measured zeta_z. Returns
  // the estimated particle position along the push (lab frame).
  double update(double t_s, double stage_m, double zeta_z_m);
  bool sheared() const { return sheared_; }
  double t_star_s() const { return t_star_; }
  double stage_at_t_star_m() const { return stage_star_; }

 private:
  double settle_, drop_fraction_, noise_;
  double zeta0_ = 0, best_ = 0, t_best_ = 0, stage_best_ = 0;
  bool started_ = false, sheared_ = false;
  double t_star_ = 0, stage_star_ = 0;
};

// y° - y(0): the mean lab position of the particle over the second half of
// a short model push (Fig. 7.5).
double settling_offset_m(const PushModel& model, double distance_m = 0.6e-6);

struct ForceControlledPushOptions {
  double target_m = 1e-6;          // wanted displacement of the particle on the sample
  double speed_m_per_s = 0;        // 0: the model's V
  double sample_interval_s = 1e-3; // the controller's rate
  double saturation_m = 0;         // |zeta_z| that stops the push (Sec. 7.5.4); 0: none
};

struct ForceControlledPushResult {
  double stage_travel_m = 0;
  double true_displacement_m = 0;       // from the simulator
  double estimated_displacement_m = 0;  // stage travel - H_xy estimate
  double error_m = 0;                   // true - target
  double t_star_s = 0;
  bool sheared = false;
  bool stopped_on_saturation = false;
};

// The closed loop of Fig. 7.4 with the simulator as the plant: the stage
// moves at V until the H_xy estimate says the particle has moved target_m
// on the sample, then stops.
ForceControlledPushResult force_controlled_push(const PushModel& model, const ForceControlledPushOptions& options);

}  // namespace telenano::physics
