// Scaling between the macro (master) and nano (slave) worlds, thesis Sec. 5.1
// and 5.2.
//  - Linear scaling (5.1), read with the ideal response (5.11): the slave
//    follows alpha_p x_m and the operator feels alpha_f F_s.
//  - Impedance (nonlinear) scaling (5.2): F* = alpha_p^4 m_c x'' +
//    alpha_p^2 b_c x' + alpha_p^2 k_c x, as printed.
//  - Factor selection (Sec. 5.1.1): Goldfarb's rules (structure-dominated
//    alpha_f = 1/alpha_p; surface-dominated alpha_f = 1/alpha_p^2, both with
//    alpha_p = L = slave range / master range) and the heuristic range rule
//    (5.3) from the device and sensor limits, with the step counts N_p, N_f
//    (5.4) and the scan-speed limit v_s <= Delta_L f_m (5.6).
// ERRATA (Sec. 5.1.1): "N_f = 400 for delta_p = 1 nm" is the open-loop
// figure; with the stage in closed loop, delta_f adds k_c delta_p.
#pragma once

namespace telenano::physics {
struct Params;
}

namespace telenano::haptics {

struct LinearScaling {
  double alpha_p = 1;  // slave / master position [m/m]
  double alpha_f = 1;  // master / slave force [N/N]
  double slave_position_for(double x_m) const { return alpha_p * x_m; }  // Eq. 5.11
  double master_force_for(double F_s) const { return alpha_f * F_s; }    // Eq. 5.11
};

// Eq. 5.2: the scaled force of a slave environment (m_c, b_c, k_c) moving
// as x_s(t), with each term scaled by its length power.
struct ImpedanceScaling {
  double alpha_p = 1;
  double m_c_kg = 0, b_c_N_s_per_m = 0, k_c_N_per_m = 0;
  double scaled_force_N(double x_s_m, double v_s_m_per_s, double a_s_m_per_s2) const;
};

// The slave's measurement limits (Sec. 5.1.1, defaults as there).
struct SlaveLimits {
  double H_m = 0.1e-6;               // initial tip height above the contact point
  double delta_max_m = 0.3e-6;       // largest indentation (<= deflection_limit_V * S)
  double delta_p_m = 10e-9;          // stage positioning resolution
  bool closed_loop = true;           // stage in closed loop: delta_f gains k_c delta_p
  double k_c_N_per_m = 8;            // cantilever stiffness
  double S_m_per_V = 0.033e-6;       // deflection sensitivity
  double deflection_limit_V = 10;    // electronics saturate at +-this
  double noise_pp_V = 0.05;          // peak-to-peak deflection noise e_c
  double f_s_min_N = -0.6e-6;        // typical slave force span used by the heuristic rule
  double f_s_max_N = 2.6e-6;
};

// The slave's limits a parameter set gives (Sec. 5.1.1): k_c of the
// cantilever; S, the saturation and the noise of the deflection
// electronics; the stage's control and its resolution (closed loop: the
// sensor's, open loop: the open-loop one; at least 1e-12 m). The slave
// force span is the thesis' "typical" -0.6 .. 2.6 uN scaled to this
// cantilever: f_s_max is the force at saturation (saturation k_c S), f_s_min
// -0.6/2.6 of it; delta_max is at most the saturation's deflection. H_m
// keeps its default (the caller's start gap).
SlaveLimits slave_limits(const physics::Params& params);

// The master's limits (Sec. 5.1.1 for the linear-motor device).
struct MasterLimits {
  double range_m = 0.02;
  double delta_p_m = 40e-6;
  double f_min_N = -18, f_max_N = 18;
  double delta_f_N = 0.1;
  double bandwidth_Hz = 1.3178;  // f_m of Eq. 5.6 (the computed Eq. 4.5 bandwidth by default)
};

struct ScalingRule {
  double alpha_p = 0, alpha_f = 0;
  // The master force span this rule asks for over the slave force span
  // (alpha_f (f_s_max - f_s_min)); above the device's span it saturates.
  double master_force_span_N = 0;
};

struct ScalingReport {
  // Slave side (Sec. 5.1.1, Eq. 5.4).
  double slave_range_m = 0;          // H + delta_max
  double delta_max_limit_m = 0;      // deflection_limit_V * S
  double force_noise_N = 0;          // noise_pp_V * k_c * S
  double force_step_N = 0;           // k_c * delta_p
  double delta_f_N = 0;              // noise (+ k_c delta_p in closed loop)
  double f_s_limit_N = 0;            // deflection_limit_V * k_c * S
  double N_p = 0;                    // (H + delta_max) / delta_p
  double N_f = 0;                    // 2 deflection_limit_V k_c S / delta_f (Eq. 5.4's 20 k_c S / delta_f)
  // Master side.
  double master_N_p = 0;             // range / delta_p
  double master_N_f = 0;             // (f_max - f_min) / delta_f
  // L of Goldfarb's rules = alpha_p of Eq. 5.3.
  double L = 0;
  ScalingRule structural, surface, heuristic;
  // Eq. 5.6.
  double feature_length_m = 0, bandwidth_Hz = 0, speed_limit_m_per_s = 0;
};

ScalingReport compute_scaling(const SlaveLimits& slave, const MasterLimits& master, double feature_length_m);

// Eq. 5.6: the largest scan speed at which a feature of length Delta_L is
// still felt within the master's bandwidth f_m.
inline double scan_speed_limit(double feature_length_m, double master_bandwidth_Hz) {
  return feature_length_m * master_bandwidth_Hz;
}

}  // namespace telenano::haptics
