// Open-loop nonlinearity of a piezo actuator (Sec. 3.5: "hysteresis and
// drift problems depending on the motion duration and range").
//
// Hysteresis: a Prandtl–Ishlinskii operator, y = w0 u + Σ w_i P_{r_i}[u],
// with n play (backlash) operators P_r of thresholds r_i = i U / (2n),
// U the half range, about the centre of the range. On a full-range cycle a
// play of threshold r opens a gap 2 min(r, U − r) at the centre, so with
// r_i ≤ U/2 the loop width there is 2 w Σ r_i; the weights
// w_i = 4h/(n + 1) and w0 = 1 − n w_i + h make that width h of the range
// and the cycle go end to end (y = u at ±U). h = 4 % is Table 3.2's
// open-loop figure. Rate-independent and cheap (n = 8 plays).
//
// Creep: after a change of the drive the displacement keeps moving by
// about g per decade of time, modelled as x = y − g Σ_k (y − c_k) with first-
// order lags c_k of time constants 10 ms … 100 s (one per decade); the DC
// gain stays 1. Drift: a constant rate added to the displacement.
#pragma once

#include <array>

namespace telenano::physics {

class PrandtlIshlinskii {
 public:
  static constexpr int kPlays = 8;
  PrandtlIshlinskii() = default;
  PrandtlIshlinskii(double centre_m, double half_range_m, double loop_fraction);
  // The state after a first loading from the centre to u (u = ±U and the
  // centre map to themselves).
  void reset(double u_m);
  double update(double u_m);  // returns y for the new input
  double output_m() const { return output_; }

 private:
  double centre_ = 0, w0_ = 1, w_ = 0;
  std::array<double, kPlays> thresholds_{};
  std::array<double, kPlays> plays_{};
  double output_ = 0;
};

class PiezoCreep {
 public:
  static constexpr int kModes = 5;
  PiezoCreep() = default;
  explicit PiezoCreep(double per_decade) : g_(per_decade) {}
  void reset(double y_m) { lags_.fill(y_m); }
  // Advance by dt with input y held; returns the creeping displacement.
  double update(double y_m, double dt_s);

 private:
  double g_ = 0.0;
  std::array<double, kModes> lags_{};
  double dt_cached_ = -1.0;                 // the decay factors below are for this dt
  std::array<double, kModes> decay_{};      // 1 − exp(−dt/τ_k)
};

}  // namespace telenano::physics
