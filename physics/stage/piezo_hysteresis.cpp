#include "physics/stage/piezo_hysteresis.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::physics {

PrandtlIshlinskii::PrandtlIshlinskii(double centre_m, double half_range_m, double loop_fraction)
    : centre_(centre_m),
      w0_(1.0 - 4.0 * loop_fraction * kPlays / (kPlays + 1) + loop_fraction),
      w_(4.0 * loop_fraction / (kPlays + 1)) {
  for (int i = 0; i < kPlays; ++i) thresholds_[i] = (i + 1) * half_range_m / (2 * kPlays);
  reset(centre_m);
}

void PrandtlIshlinskii::reset(double u_m) {
  // The state after a first loading from the centre to u.
  plays_.fill(0.0);
  update(u_m);
}

double PrandtlIshlinskii::update(double u_m) {
  const double u = u_m - centre_;
  double y = w0_ * u;
  for (int i = 0; i < kPlays; ++i) {
    // Play operator: the output follows the input only beyond ±r of it.
    plays_[i] = std::clamp(plays_[i], u - thresholds_[i], u + thresholds_[i]);
    y += w_ * plays_[i];
  }
  output_ = centre_ + y;
  return output_;
}

double PiezoCreep::update(double y_m, double dt_s) {
  if (g_ == 0.0) return y_m;
  if (dt_s != dt_cached_) {  // the stage calls with one fixed control period
    double tau = 0.01;
    for (auto& d : decay_) {
      d = 1.0 - std::exp(-dt_s / tau);
      tau *= 10.0;
    }
    dt_cached_ = dt_s;
  }
  double x = y_m;
  for (int k = 0; k < kModes; ++k) {
    lags_[k] += (y_m - lags_[k]) * decay_[k];  // exact for y held over dt
    x -= g_ * (y_m - lags_[k]);
  }
  return x;
}

}  // namespace telenano::physics
