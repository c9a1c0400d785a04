// Metrics of the master's motion in one attempt (issue 15): how far the hand
// moved the arm and how smoothly.
//
//  path length  L = sum |x(t_k+1) - x(t_k)| over the trace [m]
//  smoothness   the normalised (dimensionless) jerk of Teulings et al. 1997
//               and Hogan & Sternad 2009,
//                   NJ = sqrt( (T^5 / (2 L^2)) * integral of (d^3x/dt^3)^2 dt ),
//               T the duration. It does not depend on the move's size or
//               speed; a minimum-jerk move x = L(10 s^3 - 15 s^4 + 6 s^5),
//               s = t/T, has integral (d^3x/dt^3)^2 dt = 720 L^2 / T^5, so
//               NJ = sqrt(360) = 18.97; hesitations, corrections and tremor
//               raise it. The jerk is the third difference of x resampled at
//               `resample_dt_s` (10 ms: the 1 kHz trace's sensor steps would
//               otherwise dominate the third difference), with the arm at
//               rest before and after the trace (an abrupt start counts).
#pragma once

#include <vector>

namespace telenano::training {

struct MotionMetrics {
  double duration_s = 0;
  double path_length_m = 0;
  double normalized_jerk = 0;   // 0 when the arm did not move
};

// `t_s` strictly increasing, `x_m` the arm position at those times.
MotionMetrics motion_metrics(const std::vector<double>& t_s, const std::vector<double>& x_m,
                             double resample_dt_s = 0.01);

}  // namespace telenano::training
