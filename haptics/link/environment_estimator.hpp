// Online estimates of the slave's environment for model-mediated
// teleoperation (Mitra & Niemeyer, "Model-mediated telemanipulation",
// Int. J. Robotics Research 27(2), 2008), from what the rig measures: the
// stage reference z and the force F = k_c S V, nothing a simulator alone
// would know.
//  - stiffness and surface: in repulsive contact (F above a threshold) the
//    force follows the contact line F = k (z - z_c); k and z_c come from a
//    least-squares fit with exponential forgetting (time constant tau),
//    valid once the samples span enough z. Until then, the surface is the z
//    at which contact began (the snap-in or the first repulsive force).
//  - adhesion: the pull-off force, the most negative force before the
//    force jumps back to zero on retraction.
// update() runs in the slave's tick: noexcept, no allocation.
#pragma once

#include <cstdint>

namespace telenano::link {

struct EstimatorConfig {
  double contact_force_N = 0;  // F above this: repulsive contact (a few times the force noise)
  double jump_force_N = 0;     // a force step larger than this in one tick is a jump (snap-in, pull-off)
  double time_constant_s = 0.5;
  double min_spread_m = 0;     // the fit needs this standard deviation of z
};

struct EnvironmentEstimate {
  bool surface_valid = false, stiffness_valid = false, adhesion_valid = false;
  double surface_z_m = 0;        // z_c [m]
  double stiffness_N_per_m = 0;  // k [N/m]
  double adhesion_N = 0;         // pull-off force, > 0 [N]
};

class EnvironmentEstimator {
 public:
  explicit EnvironmentEstimator(const EstimatorConfig& config) : config_(config) {}
  void update(double z_m, double force_N, double dt_s) noexcept;
  const EnvironmentEstimate& estimate() const noexcept { return estimate_; }
  bool in_contact() const noexcept { return in_contact_; }

 private:
  EstimatorConfig config_;
  EnvironmentEstimate estimate_;
  // Exponentially weighted sums of the repulsive samples (z relative to z_ref_).
  double s0_ = 0, sz_ = 0, sf_ = 0, szz_ = 0, szf_ = 0, z_ref_ = 0;
  bool have_ref_ = false, in_contact_ = false, primed_ = false;
  double previous_F_ = 0, previous_z_ = 0, min_F_ = 0;
};

}  // namespace telenano::link
