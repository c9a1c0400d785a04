// The particle-pushing model of thesis Ch. 7 (Sec. 7.2-7.4, Fig. 7.1, 7.3):
// the constants of one pushing configuration, built once from a parameter
// set. The simulator (physics/pushing/push_simulator.hpp), the closed forms
// (physics/pushing/push_static.hpp), the condition checker (physics/pushing/push_conditions.hpp)
// and the tribology estimator (physics/tribology/tribology.hpp) all read this.
//
// Frame (the sample frame of Fig. 7.3, y-z plane): Y is the stage motion
// (V = dy_s/dt > 0), Z is up, angles are counter-clockwise from +Y. The
// cantilever is tilted by alpha: its beam axis is e_b = (cos a, sin a) and
// its normal e_n = (-sin a, cos a), the frame of Eq. 3.3 rotated by
// R_x(alpha) (physics/probe/cantilever.hpp, compliance_matrix_tilted). The
// deflections zeta_y = e_b . u and zeta_z = e_n . u are the tip displacement
// u seen in that frame. The tip touches the particle at the contact angle
// beta: n = (cos b, sin b) points from the particle centre to the contact,
// t = (-sin b, cos b) is the counter-clockwise tangent, gamma = beta - alpha.
//
// Contact laws (Eq. 7.4, 7.5 made continuous, physics/forces/surface_forces.hpp):
// the normal force at gap h is the non-contact sum for h >= a0 and, below a0,
// the sum at a0 plus the Hertz repulsion (4/3) E* sqrt(R) (a0 - h)^(3/2). The
// attraction at contact A = -F(a0) is the "adhesion" of Eq. 7.8 (A_as =
// 4 pi R_a gamma_L plus the electrostatic term when U != 0); the Hertz part
// P_H = F + A is the load that friction and the contact radius see
// (f <= mu (F_as + A_as), Eq. 7.8). Tangential stiffness (Mindlin, ERRATA on
// k_as*): 8 G* a with 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 and a the contact
// radius. Rolling resistance (derived in docs/pushing.md): the substrate
// contact takes a moment up to M_r = lambda_r a (P + A), with the tilting
// stiffness (4/3) E* a^3 of a circular contact below it.
#pragma once

#include <Eigen/Core>

#include "physics/forces/surface_forces.hpp"
#include "physics/params/params.hpp"

namespace telenano::physics {

using Vec2 = Eigen::Vector2d;

// How the cantilever's y-z stiffness is modelled.
enum class PushCantilever {
  coupled,   // the full compliance of Eq. 3.3 (c2, c3), tilted by alpha
  diagonal,  // Sec. 7.3.3 / Eq. 7.8: k_y = k_c/c2 along the beam, k_z = k_c, no coupling
};

// Model choices that are not physical parameters (closed-form limits).
struct PushOptions {
  PushCantilever cantilever = PushCantilever::coupled;
  // Eq. 7.8's static model: the particle does not rotate (the rolling
  // contact takes any moment). Off, it turns as the moments require.
  bool lock_rotation = false;
  // Multiplies the contact stiffnesses (Hertz and Mindlin); a large value is
  // the rigid-contact limit of the closed forms. The contact radius used for
  // rolling resistance and tribology stays that of the real moduli.
  double contact_stiffness_scale = 1.0;
};

// One contact: its force law and elastic constants.
struct PushContact {
  SurfaceForceParams forces;   // non-contact law (radius = R_a, or R~ for the tip)
  double radius_m = 0;         // R of the Hertz law (R_a or R~ = R_t R_a/(R_t + R_a), Eq. 7.3)
  double reduced_modulus_Pa = 0;  // E*
  double shear_modulus_Pa = 0;    // G* (Mindlin)
  double adhesion_N = 0;          // A = -F(a0), the attraction at contact (> 0)
  double stiffness_scale = 1.0;
  double mu_static = 0, mu_kinetic = 0;

  // Normal force at gap h (repulsive > 0), with the meniscus formed.
  double normal_force_N(double gap_m) const;
  // Hertz part P_H = F + A (0 out of contact) and its contact radius.
  double hertz_load_N(double gap_m) const;
  // a = (3 R P_H / (4 E*))^(1/3) of the real moduli.
  double contact_radius_m(double hertz_load_N) const;
  // The same from the gap: sqrt(R delta) times scale^(1/3) (no cube root).
  double contact_radius_at_gap_m(double gap_m) const;
  double radius_scale = 1.0;      // cbrt(stiffness_scale)
  // Mindlin 8 G* a (scaled), 0 out of contact.
  double tangential_stiffness_N_per_m(double gap_m) const;
};

struct PushModel {
  Params params;  // the set it was built from
  PushOptions options;

  // Geometry.
  double particle_radius_m = 0;  // R_a
  double tip_radius_m = 0;       // R_t
  double reduced_radius_m = 0;   // R~ (Eq. 7.3)
  double out_of_roundness = 0;   // epsilon
  double tilt_rad = 0;           // alpha
  double contact_angle_rad = 0;  // beta (initial)
  Vec2 beam_axis{1, 0}, normal_axis{0, 1};  // e_b, e_n
  Vec2 contact_normal{1, 0}, contact_tangent{0, 1};  // n, t at beta

  // Cantilever (sample frame).
  double k_c_N_per_m = 0;
  double c2 = 0, c3 = 0;        // Eq. 3.3
  Eigen::Matrix2d compliance_m_per_N;  // C: u = C F
  Eigen::Matrix2d stiffness_N_per_m;   // K = C^-1
  double mass_kg = 0;            // m_c* = k_c/(4 pi^2 f_r^2) (ERRATA)
  double damping_N_s_per_m = 0;  // b_y = b_z = 2 pi f_r m_c*/Q_c (Sec. 7.3.3)

  // Contacts and friction.
  PushContact substrate;  // particle-substrate (Eq. 7.4)
  PushContact tip;        // tip-particle (Eq. 7.5, Derjaguin)
  double slip_weakening_m = 0;   // d_c
  double rolling_fraction = 0;   // lambda_r
  double shear_strength_Pa = 0;  // kappa (Eq. 7.20)
  double speed_m_per_s = 0;      // V

  // Unloaded equilibrium gaps (P_H = A).
  double substrate_gap0_m = 0, tip_gap0_m = 0;
  // The shortest slip-weakening distance at zero load: the length the
  // quasi-static steps are measured against.
  double length_scale_m = 0;
  // Periods of the tip on the cantilever alone (softest and stiffest
  // direction): the bounds of a slip event's time step.
  double soft_period_s = 0, stiff_period_s = 0;

  // d_c of a contact at Hertz load P: the parameter, or the contact radius.
  double weakening_distance_m(const PushContact& c, double hertz_load_N) const;
};

// InputError when a value makes the model meaningless (e.g. a contact with
// no attraction and no load cannot start).
PushModel make_push_model(const Params& params, const PushOptions& options = {});

// tau(beta) = cos b / (1 + sin b): the tip friction-to-normal ratio that
// balances the moments on a free particle (Eq. 7.11 with theta'' = 0 gives
// f_as = f_ta; docs/pushing.md).
double torque_balance_ratio(double contact_angle_rad);

// Hertz penetration for a given Hertz load of a contact (inverse of P_H).
double hertz_penetration_m(const PushContact& c, double hertz_load_N);

}  // namespace telenano::physics
