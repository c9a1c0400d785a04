#include "physics/piezo_hysteresis.hpp"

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
  double x = y_m;
  double tau = 0.01;
  for (auto& c : lags_) {
    c += (y_m - c) * (1.0 - std::exp(-dt_s / tau));  // exact for y held over dt
    x -= g_ * (y_m - c);
    tau *= 10.0;
  }
  return x;
}

}  // namespace telenano::physics
