// Closed forms of the pushing model (thesis Sec. 7.3.3, Eq. 7.8-7.12, with
// ERRATA and the derivations of docs/pushing.md): the static phase and its
// shear point y*, and the steady states after it. The simulator
// (physics/pushing/push_simulator.hpp) reproduces each in the limit it assumes;
// the tests check that.
//
// Two static models:
//  - locked (Eq. 7.8 as the thesis writes it): the particle does not turn,
//    tip, particle and stage move together, y* = mu A / (K_YY - mu K_ZY)
//    with K the sample-frame cantilever stiffness (of the push direction:
//    K_YY is the horizontal force per stage travel); for the diagonal
//    cantilever (k_y = k_c/c2, k_z = k_c) this is Eq. 7.9 exactly.
//  - free (the particle turns as its moments require, Eq. 7.11 with
//    theta'' = 0): the tip must supply f_ta = tau F_ta with
//    tau = cos b / (1 + sin b); then the substrate carries P_H = A + F_ta and
//    shears at F_ta* = mu_as^s A / (tau - mu_as^s).
#pragma once

#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

// ------------------------------------------------------------ Eq. 7.9
// The shear point of Eq. 7.9 as printed (stage travel y*), for adhesion A,
// stiffnesses k_y, k_z and tilt alpha. Negative or infinite: no shear.
double eq_7_9_shear_point_m(double mu_s, double adhesion_N, double k_y, double k_z, double alpha_rad);
// The upper bound of Eq. 7.10 (y* >= 0): (k_y cot a + k_z tan a) / (k_y - k_z).
double eq_7_10_upper_bound(double k_y, double k_z, double alpha_rad);
// The lower bound of Eq. 7.7 / 7.10: cos b / (2 (1 + R_a/R_t)).
double eq_7_7_lower_bound(double beta_rad, double particle_radius_m, double tip_radius_m);
// k_y = k_c/c2 and k_z = k_c of a model (Sec. 7.3.3).
double model_k_y(const PushModel& m);
double model_k_z(const PushModel& m);

// ------------------------------------------------------- static phase
struct ShearPoint {
  bool exists = false;         // false: the push jams (mu too high for the geometry)
  double tip_normal_N = 0;     // F_ta*
  double tip_friction_N = 0;   // f_ta* (on the particle along -t)
  double shear_force_N = 0;    // f_as* = mu_as^s (F_as + A_as) (Eq. 7.20)
  double substrate_load_N = 0; // F_as + A_as
  double stage_m = 0;          // y*: stage travel at the shear point (rigid contacts)
  double zeta_z_m = 0;         // zeta_z* = e_n . C F (Eq. 7.21 corrected)
  double zeta_y_m = 0;
  double zeta_lateral_m = 0;   // e_X . C F: the torsional signal (0 for a push along the beam)
};
// Locked particle (Eq. 7.8/7.9 generalised to the model's K).
ShearPoint locked_shear_point(const PushModel& m);
// Free particle (torque balance).
ShearPoint free_shear_point(const PushModel& m);

// ------------------------------------------------------ steady states
enum class SteadyRegime { sliding, rolling };
struct SteadyState {
  bool valid = false;          // the assumptions of the regime hold (see `why`)
  const char* why = "";
  SteadyRegime regime = SteadyRegime::sliding;
  double tip_normal_N = 0;     // F_ta
  double tip_friction_N = 0;   // f_ta (on the particle along -t)
  double substrate_friction_N = 0;  // f_as
  double substrate_load_N = 0;      // F_as + A_as
  double rolling_moment_N_m = 0;    // |M|
  Vec2 force_on_tip_N{0, 0};
  double zeta_y_m = 0, zeta_z_m = 0;  // zeta = C F (Eq. 7.12, first two lines)
  double particle_y_m = 0;     // particle centre from its start, rigid contacts
};
// Pure sliding, no rolling (Eq. 7.12 corrected): f_ta = tau F_ta from the
// moments, F_as + A_as = A_as + F_ta, f_as = mu_as^k (A_as + F_ta), so
// F_ta = mu_as^k A_as / (tau - mu_as^k). Valid while the tip holds f_ta.
// `beta_rad` (default: the model's beta) lets a test evaluate it at the
// contact angle beta~ the particle settled to.
SteadyState sliding_steady_state(const PushModel& m, double beta_rad = -1);
// Rolling: the substrate contact sticks and resists with M_r, the tip slides
// at mu_ta^k: F_ta cos b - f_ta (1 + sin b) = M_r / R_a with
// f_ta = mu_ta^k (F_ta + A_ta) (solved with M_r(P_H) by bisection).
SteadyState rolling_steady_state(const PushModel& m);
// Eq. 7.12 as printed (for comparison; it takes f_ta = F_ta cos b/(1 + sin b)
// in the y balance but mu_ta^k (F_ta + A_ta) in the z balance).
double eq_7_12_tip_normal_N(const PushModel& m);

// The regime the closed forms predict, and the stick-slip criterion
// (linear slip weakening is unstable when (mu_s - mu_k) P_H / d_c exceeds
// the stiffness k_sys the slipping contact sees).
struct RegimePrediction {
  const char* behaviour = "sliding";  // sliding | stick-slip | rolling | stuck
  const char* reason = "";
  double weakening_rate_N_per_m = 0;  // (mu_s - mu_k) P_H / d_c of the slipping contact
  double system_stiffness_N_per_m = 0;
};
RegimePrediction predict_regime(const PushModel& m);

}  // namespace telenano::physics
