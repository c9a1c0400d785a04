// Tribology from the normal deflection (thesis Sec. 7.6, Eq. 7.19-7.21 with
// ERRATA): find the shearing peaks zeta_z* of a zeta_z(t) trace, turn the
// first one into the tip-particle normal force, the shear force f_as*, the
// static friction mu_as^s and the contact radius a* = sqrt(f*/(pi kappa)),
// and classify what followed the shear point: a straight trace is sliding,
// a saw-tooth stick-slip, a sinusoid rolling (Fig. 7.25).
//
// Corrected Eq. 7.19-7.21 (docs/pushing.md, "Tribology"): at the shear point
// the tip presses with F_ta along -n and rubs with f_ta = r F_ta along -t.
//   zeta_z* = e_n . C (n + r t) F_ta        (Eq. 7.21: c_zeta = 1/(e_n . C (n + r t)),
//                                            = k_c / (sin g + r cos g + (cos g - r sin g) c3))
//   f_as*   = F_ta (cos b - r sin b)         (the horizontal push = the shear force)
//   mu_as^s = f_as* / (A_as + F_ta (sin b + r cos b))   (Eq. 7.19, + sign as Eq. 7.11)
//   a*      = sqrt(f_as* / (pi kappa))       (Eq. 7.20)
// r is the tip's friction ratio: tau(beta) = cos b/(1 + sin b) from the
// particle's moment balance (default), or mu_ta^s as the thesis assumes.
#pragma once

#include <cstddef>
#include <vector>

#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

struct DeflectionTrace {
  std::vector<double> t_s;
  std::vector<double> zeta_z_m;
};

// Robust white-noise level: the median absolute first difference / (0.6745 sqrt 2).
double trace_noise_m(const std::vector<double>& z);

struct ShearPeak {
  std::size_t index = 0;
  double t_s = 0;
  double zeta_z_m = 0;       // smoothed value at the peak (signed, as in the trace)
  double deflection_m = 0;   // |peak - baseline|: the zeta_z* of Eq. 7.19
  double drop_m = 0;         // release after the peak (its right-hand prominence)
  std::size_t release_index = 0;  // where the release ends (the lowest point before a higher one)
};

struct PeakOptions {
  double min_drop_fraction = 0.02;  // of the largest excursion from the baseline
  double noise_factor = 6.0;        // and of the smoothed noise
  std::size_t smooth_window = 0;    // samples; 0: chosen from the length and noise
};

// Peaks of polarity * (zeta_z - baseline), polarity being the sign of the
// largest excursion (the thesis' deflection is negative, Fig. 7.27; this
// model's is positive), whose release exceeds the thresholds.
std::vector<ShearPeak> detect_shear_peaks(const DeflectionTrace& trace, const PeakOptions& options = {});

enum class TipFrictionRatio { torque_balance, thesis_static };

// The model's loading curve: zeta_z and the substrate's shear force and load
// along the static phase, with the substrate kept from slipping. Inverting
// it at zeta_z* gives f_as* and F_as + A_as without assuming how the
// particle shares its moment between the tip and its rolling contact (the
// closed form takes the torque balance f_ta = tau F_ta).
struct LoadingCurve {
  std::vector<double> zeta_z_m, shear_force_N, substrate_load_N, tip_normal_N;
};
LoadingCurve loading_curve(const PushModel& model, double zeta_z_max_m);

struct ModelEstimate {
  bool valid = false;        // zeta_z* lies on the curve
  double shear_force_N = 0;  // f_as*
  double substrate_load_N = 0;
  double tip_normal_N = 0;
  double mu_s = 0;
  double contact_radius_m = 0;
};
ModelEstimate estimate_on_curve(const PushModel& model, const LoadingCurve& curve, double zeta_z_star_m);

struct TribologyEstimate {
  double zeta_z_star_m = 0;
  double tip_friction_ratio = 0;  // r
  double c_zeta_N_per_m = 0;      // Eq. 7.21
  double tip_normal_N = 0;        // c_zeta zeta_z* (ERRATA: the normal force)
  double shear_force_N = 0;       // f_as*
  double mu_s = 0;                // mu_as^s
  double contact_radius_m = 0;    // a*
};
TribologyEstimate estimate_from_peak(const PushModel& model, double zeta_z_star_m,
                                     TipFrictionRatio ratio = TipFrictionRatio::torque_balance);

// Classification of the trace after the shear point (docs/pushing.md):
//  1. fit and remove a straight line; if what is left is no larger than the
//     noise (3 sigma of the smoothed trace, and 1 % of the level) the motion
//     is steady: sliding;
//  2. otherwise it is periodic: find the dominant period (periodogram) and
//     fit a sinusoid there. A sinusoid explains all of a rolling trace's
//     variance (R^2 -> 1); a saw-tooth's fundamental only 6/pi^2 = 61 %. A
//     saw-tooth also rises slowly and drops fast (stick, then slip): the
//     fraction of the period spent rising is far from 1/2;
//  3. stick-slip when R^2 < 0.8 or |2 rise - 1| > 0.4, rolling otherwise.
struct TraceFeatures {
  double level_m = 0;         // mean
  double noise_m = 0;         // of the raw trace
  double residual_rms_m = 0;  // smoothed, after the straight line
  double period_s = 0;        // dominant period (0 when steady)
  double sine_r2 = 0;         // variance fraction of the sinusoid at that period
  double rise_fraction = 0;   // time fraction with a rising (smoothed) trace
};
struct TraceClassification {
  const char* behaviour = "sliding";  // sliding | stick-slip | rolling
  const char* reason = "";
  TraceFeatures features;
};
TraceClassification classify_trace(const DeflectionTrace& after_shear);

struct TribologyResult {
  std::vector<ShearPeak> peaks;
  bool has_peak = false;
  TribologyEstimate estimate;        // from the first peak, corrected Eq. 7.19-7.21
  ModelEstimate model_estimate;      // from the first peak, the model's loading curve
  TraceClassification classification;  // of the trace after the first peak
};
TribologyResult analyse_trace(const PushModel& model, const DeflectionTrace& trace,
                              TipFrictionRatio ratio = TipFrictionRatio::torque_balance,
                              const PeakOptions& options = {});

}  // namespace telenano::physics
