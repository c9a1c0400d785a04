#include "haptics/link/environment_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::link {

void EnvironmentEstimator::update(double z, double F, double dt_s) noexcept {
  if (!std::isfinite(z) || !std::isfinite(F) || !(dt_s > 0)) return;
  if (!primed_) {
    previous_F_ = F, previous_z_ = z, primed_ = true;
    return;
  }
  const double step = F - previous_F_;
  // Contact begins at a snap-in (a jump toward attraction) or a repulsive force.
  if (!in_contact_ && (F > config_.contact_force_N || step < -config_.jump_force_N)) {
    in_contact_ = true;
    min_F_ = F;
    if (!estimate_.stiffness_valid) estimate_.surface_z_m = z, estimate_.surface_valid = true;
  }
  if (in_contact_) {
    min_F_ = std::min(min_F_, F);
    // Pull-off: a jump back up to about zero from an attractive force, while retracting.
    if (previous_F_ < -config_.jump_force_N && step > config_.jump_force_N && std::abs(F) < config_.jump_force_N &&
        z <= previous_z_) {
      estimate_.adhesion_N = -min_F_;
      estimate_.adhesion_valid = true;
      in_contact_ = false;
    } else if (estimate_.surface_valid && z < estimate_.surface_z_m - 2 * config_.min_spread_m &&
               std::abs(F) < config_.jump_force_N) {
      in_contact_ = false;  // retracted well above the surface without an adhesive jump
    }
  }
  // The contact line, from the repulsive samples.
  if (F > config_.contact_force_N) {
    if (!have_ref_) z_ref_ = z, have_ref_ = true;
    const double decay = std::exp(-dt_s / config_.time_constant_s), x = z - z_ref_;
    s0_ = decay * s0_ + 1;
    sz_ = decay * sz_ + x;
    sf_ = decay * sf_ + F;
    szz_ = decay * szz_ + x * x;
    szf_ = decay * szf_ + x * F;
    const double mz = sz_ / s0_, mf = sf_ / s0_;
    const double var = szz_ / s0_ - mz * mz, cov = szf_ / s0_ - mz * mf;
    if (s0_ > 20 && var > config_.min_spread_m * config_.min_spread_m && cov > 0) {
      const double k = cov / var;
      estimate_.stiffness_N_per_m = k;
      estimate_.surface_z_m = z_ref_ + mz - mf / k;
      estimate_.stiffness_valid = estimate_.surface_valid = true;
    }
  }
  previous_F_ = F, previous_z_ = z;
}

}  // namespace telenano::link
