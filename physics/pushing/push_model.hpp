// The particle-pushing model of thesis Ch. 7 (Sec. 7.2-7.4, Fig. 7.1, 7.3):
// the constants of one pushing configuration, built once from a parameter
// set. The simulator (physics/pushing/push_simulator.hpp), the closed forms
// (physics/pushing/push_static.hpp), the condition checker (physics/pushing/push_conditions.hpp)
// and the tribology estimator (physics/tribology/tribology.hpp) all read this.
//
// Frames. The cantilever frame of Eq. 3.3: X across the beam, Y along it
// toward its base, Z up; the cantilever is tilted by alpha about X (beam
// axis e_b = (0, cos a, sin a), normal e_n = (0, -sin a, cos a),
// physics/probe/cantilever.hpp). A push runs in its own frame (s, l, z):
// e_s the stage motion (V = dy_s/dt > 0), e_z up, e_l = e_z x e_s. The push
// direction phi (push_direction_deg) is the angle of the particle's motion
// on the sample from the cantilever axis pointing away from the base,
// counter-clockwise seen from above; the stage then moves along
// e_s = (-sin phi, cos phi, 0). phi = 0 is the thesis' push along y (Fig.
// 7.3): e_s = Y, and its (s, z) plane is the y-z plane of Sec. 7.3.3.
// The deflections zeta_y = e_b . u, zeta_z = e_n . u (the measured normal
// signal) and zeta_lateral = e_X . u (the lateral, torsional signal) are the
// tip displacement u seen in the cantilever frame. The tip touches the
// particle at the contact angle beta: n = cos b e_s + sin b e_z points from
// the particle centre to the contact, t = -sin b e_s + cos b e_z.
//
// Contacts (docs/pushing.md Sec. 2): unilateral and rigid (Signorini), with
// the attraction at contact A = -F(a0) of Eq. 7.4/7.5 (the "adhesion" of
// Eq. 7.8: A_as = 4 pi R_a gamma_L plus the electrostatic term) acting
// while closed and the non-contact law beyond; the contact's reaction
// P_H >= 0 is the load that friction and the contact radius see
// (f <= mu (F_as + A_as) = mu P_H, Eq. 7.8). Coulomb friction with static
// and kinetic coefficients (slip weakening over d_c), rolling resistance
// M <= M_r = lambda_r a P_H and pivoting resistance (3 pi/16) mu a P_H at the
// substrate (a the Hertz contact radius of P_H).
#pragma once

#include <Eigen/Core>

#include "physics/forces/surface_forces.hpp"
#include "physics/params/params.hpp"

namespace telenano::physics {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// How the cantilever's stiffness is modelled.
enum class PushCantilever {
  coupled,   // the full compliance of Eq. 3.3 (c1, c2, c3), tilted by alpha
  diagonal,  // Sec. 7.3.3 / Eq. 7.8: k_y = k_c/c2 along the beam, k_z = k_c, k_x = k_c/c1, no coupling
};

// Model choices that are not physical parameters (closed-form limits).
struct PushOptions {
  PushCantilever cantilever = PushCantilever::coupled;
  // Eq. 7.8's static model: the particle does not rotate (the rolling
  // contact takes any moment). Off, it turns as the moments require.
  bool lock_rotation = false;
  // Multiplies the contact stiffnesses (Hertz, Mindlin, tilting); a large
  // value is the rigid-contact limit of the closed forms. The contact radius
  // used for rolling resistance and tribology stays that of the real moduli.
  double contact_stiffness_scale = 1.0;
  // Solve the spatial (3-D) contact problem even where the push is planar
  // (phi = 0 or 180 deg, where it reduces exactly to the (s, z) plane).
  bool spatial = false;
  // Real-time use (the virtual rig, the predictive display): a push off
  // the axis is stepped in its (s, z) plane with the lateral direction
  // condensed out: no lateral contact force, so the in-plane stiffness is
  // the inverse of C's (s, z) block and the tip's lateral deflection
  // follows the in-plane force through C (zeta_lateral). Exact at phi = 0,
  // 180 deg; the 3-D problem is slower and a stick-slipping particle's
  // 3-D slip events can still fail to verify (docs/pushing.md Sec. 12).
  bool condense_lateral = false;
};

// One contact: its force law and elastic constants. Overlaps delta are
// measured from the contact distance a0 (delta = a0 - h > 0 in contact).
struct PushContact {
  SurfaceForceParams forces;   // non-contact law (radius = R_a, or R~ for the tip)
  double radius_m = 0;         // R of the Hertz law (R_a or R~ = R_t R_a/(R_t + R_a), Eq. 7.3)
  double reduced_modulus_Pa = 0;  // E*
  double shear_modulus_Pa = 0;    // G* (Mindlin)
  double adhesion_N = 0;          // A = -F(a0), the attraction at contact (> 0)
  double stiffness_scale = 1.0;
  double mu_static = 0, mu_kinetic = 0;

  // Normal force at a separation h >= a0 (repulsive > 0), meniscus formed.
  double normal_force_N(double separation_m) const noexcept;
  // Hertz load P_H = s (4/3) E* sqrt(R) delta^(3/2) and its slope dP_H/d delta.
  double hertz_load_N(double overlap_m) const noexcept;
  double hertz_stiffness_N_per_m(double overlap_m) const noexcept;
  // The overlap of a Hertz load (its inverse).
  double overlap_m(double hertz_load_N) const noexcept;
  // Hertz contact radius a = (3 R P_H / (4 E*))^(1/3) of the real moduli.
  double contact_radius_m(double hertz_load_N) const noexcept;
  // The contact radius of the scaled law at an overlap, sqrt(R delta) s^(1/3).
  double contact_radius_at_overlap_m(double overlap_m) const noexcept;
  // Mindlin 8 G* a (scaled), tilting (4/3) E* a^3 and twisting (16/3) G* a^3
  // stiffnesses at an overlap (0 out of contact).
  double tangential_stiffness_N_per_m(double overlap_m) const noexcept;
  double tilting_stiffness_N_m_per_rad(double overlap_m) const noexcept;
  double twisting_stiffness_N_m_per_rad(double overlap_m) const noexcept;
};

// The push frame of a direction phi: the cantilever seen in (s, l, z).
struct PushFrame {
  double direction_rad = 0;
  Eigen::Matrix3d compliance_m_per_N = Eigen::Matrix3d::Identity();  // C: u = C F
  Eigen::Matrix3d stiffness_N_per_m = Eigen::Matrix3d::Identity();   // K = C^-1
  Vec3 stage_axis{1, 0, 0};  // e_s in the cantilever frame (X, Y, Z)
  Vec3 beam_axis{0, 0, 0}, normal_axis{0, 0, 0}, lateral_axis{0, 0, 0};  // e_b, e_n, e_X in (s, l, z)
  // The lateral direction decouples from (s, z) (phi = 0, 180 deg for the
  // coupled cantilever): the push stays in its plane.
  bool planar = true;
  bool condensed = false;  // planar by PushOptions::condense_lateral (stiffness_N_per_m is the condensed one)
  // Periods of the tip on the cantilever alone, softest and stiffest direction.
  double soft_period_s = 0, stiff_period_s = 0;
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
  Vec2 contact_normal{1, 0}, contact_tangent{0, 1};  // n, t at beta in the (s, z) plane

  // Cantilever.
  double k_c_N_per_m = 0;
  double c1 = 0, c2 = 0, c3 = 0;  // Eq. 3.3
  Eigen::Matrix3d cantilever_compliance_m_per_N = Eigen::Matrix3d::Identity();  // tilted, cantilever frame
  double mass_kg = 0;            // m_c* = k_c/(4 pi^2 f_r^2) (ERRATA)
  double damping_N_s_per_m = 0;  // b = 2 pi f_r m_c*/Q_c (Sec. 7.3.3), every direction

  // The push at the set's direction (push_direction_deg) and its (s, z)
  // plane as the closed forms see it: the in-plane block of C with no
  // lateral force, its inverse, and e_b, e_n projected on the plane.
  PushFrame frame;
  Eigen::Matrix2d compliance_m_per_N = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d stiffness_N_per_m = Eigen::Matrix2d::Identity();
  Vec2 beam_axis{1, 0}, normal_axis{0, 1};

  // The particle (Eq. 7.11's m_a, I_0).
  double particle_mass_kg = 0;     // m_a = rho 4/3 pi R_a^3
  double particle_inertia_kg_m2 = 0;  // I_0 = 2/5 m_a R_a^2

  // Contacts and friction.
  PushContact substrate;  // particle-substrate (Eq. 7.4)
  PushContact tip;        // tip-particle (Eq. 7.5, Derjaguin)
  double slip_weakening_m = 0;   // d_c (0: each contact's radius)
  double rolling_fraction = 0;   // lambda_r
  double shear_strength_Pa = 0;  // kappa (Eq. 7.20)
  double speed_m_per_s = 0;      // V

  // The shortest slip-weakening distance at zero load: the length the
  // quasi-static steps are measured against.
  double length_scale_m = 0;

  // d_c of a contact at Hertz load P: the parameter, or the contact radius.
  double weakening_distance_m(const PushContact& c, double hertz_load_N) const noexcept;
};

// InputError when a value makes the model meaningless (e.g. a contact with
// no attraction and no load cannot start).
PushModel make_push_model(const Params& params, const PushOptions& options = {});

// The cantilever seen by a push in direction phi (allocation-free).
PushFrame push_frame(const PushModel& model, double direction_rad) noexcept;

// The push direction phi (push_direction_deg) of a push that moves the
// particle along `direction` on the sample (x, y; z up): phi is the angle
// from the cantilever axis pointing away from its base to `direction`,
// counter-clockwise from +x toward +y. `cantilever_angle_rad` is the beam's
// direction from the tip toward its base on the sample: 0 toward -y, pi/2
// toward +x (app/vision/om_camera.hpp's cantilever_angle_deg), so by
// default phi = atan2(-d_x, d_y): a push along +y is the thesis' push.
double push_direction_rad(const Vec2& direction, double cantilever_angle_rad = 0) noexcept;
// Its inverse: the unit direction on the sample of a push at phi.
Vec2 push_direction_on_sample(double direction_rad, double cantilever_angle_rad = 0) noexcept;
// The push frame's e_l = e_z x e_s on the sample for a push along the unit
// `direction` (e_s, the stage motion, is -direction there): where the
// simulator's particle_lateral_m points.
inline Vec2 push_lateral_on_sample(const Vec2& direction) noexcept { return {direction.y(), -direction.x()}; }

// Tip displacement u = C F (push frame) and the three measured deflections
// of a force on the tip.
struct Deflections {
  double zeta_y_m = 0, zeta_z_m = 0, zeta_lateral_m = 0;
};
Deflections deflections_of_displacement(const PushFrame& frame, const Vec3& u_m) noexcept;

// tau(beta) = cos b / (1 + sin b): the tip friction-to-normal ratio that
// balances the moments on a free particle (Eq. 7.11 with theta'' = 0 gives
// f_as = f_ta; docs/pushing.md).
double torque_balance_ratio(double contact_angle_rad);

}  // namespace telenano::physics
