// The dynamic pushing model (thesis Eq. 7.11, with ERRATA and the
// derivations of docs/pushing.md) as a nonsmooth dynamical system, stepped
// in time while the stage moves.
//
// Bodies (push frame (s, l, z) of physics/pushing/push_model.hpp): the tip,
// a point of mass m_c* on the cantilever's stiffness K (3 x 3, Eq. 3.3 with
// c1, c2, c3) with its damping; the particle, a rigid sphere of its real
// mass m_a and inertia I_0 = 2/5 m_a R_a^2 (position, velocity, orientation,
// angular velocity). Two unilateral contacts, rigid (Signorini) with the
// attraction A of Eq. 7.4/7.5 while closed and the non-contact force law
// beyond:
//   substrate: normal reaction P_H >= 0, Coulomb friction |f| <= mu P_H
//              (mu_as^s while it sticks, weakening to mu_as^k over the slip
//              d_c once it slips, healed when it sticks again), rolling
//              resistance |M| <= lambda_r a P_H, pivoting resistance
//              |M_z| <= (3 pi/16) mu a P_H (Lubkin),
//   tip:       P_H >= 0 and Coulomb friction with mu_ta^s, mu_ta^k.
// Sliding, stick-slip and rolling are not chosen: they are what these
// contact laws do under the loads.
//
// Time stepping: Moreau-Jean (theta-method on the smooth forces, impulses
// for the contacts at the velocity level with the gap kept by the
// Anitescu-Potra position term g/h), one linear complementarity problem per
// step in the Stewart-Trinkle form (friction cones as pyramids: exact in
// the (s, z) plane, 8 generators in 3-D), solved by Lemke's method
// (physics/numerics/lcp.hpp). With the particle's mass the problem has a
// solution for every configuration and step (Anitescu & Potra 1997): there
// is no configuration without an answer. Steps: long implicit (theta = 1)
// steps while the motion is quasi-static (V = 1 um/s against MHz modes),
// which approach each contact's limit in halving steps; when a step finds
// a contact giving way abruptly (a slip or a separation much larger than
// the stage moved), it is redone as a slip event in steps that resolve the
// tip's period (theta near 1/2) until the contacts stick again.
//
// Real-time use (the live predictive display): build the model once, then
// step_push(model, state, dt, V) advances the state by dt with no
// allocation and no exceptions; observe() gives the quantities to draw.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "physics/numerics/mlcp.hpp"
#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

// One friction contact's memory.
struct FrictionHistory {
  // The force of its elastic spring (push frame): on the tip (tip contact),
  // on the particle (substrate), the moment on the particle (rolling: about
  // e_s, e_l; pivoting: about e_z) [N, N m].
  Vec3 force{0, 0, 0};
  double slip_since_stick = 0;   // m (rad for rolling) slipped since it last stuck
  double total_slip = 0;         // m (rad) slipped in all
  bool sticking = true;
  int stick_to_slip = 0;         // transitions stick -> slip
};

// The forces of the last step (thesis names in comments; push frame).
struct PushForces {
  double tip_normal_N = 0;         // F_ta: tip-particle normal force (compressive > 0) = P_H,t - A_ta
  double tip_friction_N = 0;       // f_ta: on the tip along +t (= on the particle along -t, Eq. 7.11 sign)
  double tip_lateral_friction_N = 0;  // the tip's friction out of the push plane (along n x e_z)
  double substrate_load_N = 0;     // P_H = F_as + A_as: the reaction of the substrate contact
  double substrate_normal_N = 0;   // the net normal force on the particle from the substrate (P_H - A_as)
  double substrate_friction_N = 0; // f_as: on the particle, +s
  double substrate_lateral_friction_N = 0;  // on the particle, +l
  double rolling_moment_N_m = 0;   // moment of the rolling contact on the particle (about -e_l)
  double tip_load_N = 0;           // P_H of the tip contact
  double contact_angle_rad = 0;    // beta~: elevation of the line of centres (Fig. 7.14)
  Vec3 contact_normal{1, 0, 0};    // n~: unit vector from the particle centre to the tip
  double substrate_contact_radius_m = 0;
  double substrate_utilization = 0;  // |f_as| / (mu P_H) (1 while it slips)
  double rolling_utilization = 0;
  double tip_utilization = 0;
  Vec3 force_on_tip_N{0, 0, 0};
};

enum class ShearKind : std::uint8_t { none, substrate, rolling };

struct PushState {
  PushFrame frame;             // the cantilever seen by this push
  double time_s = 0;
  double clock_target_s = 0;   // where the running step_push calls have asked the clock to be
  double stage_m = 0;          // y_s: stage travel along e_s since contact
  Vec3 tip_m{0, 0, 0};         // u: tip deflection
  Vec3 tip_velocity_m_per_s{0, 0, 0};
  Vec3 tip_rest_m{0, 0, 0};    // tip apex centre at u = 0
  Vec3 particle_m{0, 0, 0};    // particle centre (lab)
  Vec3 particle_velocity_m_per_s{0, 0, 0};
  Vec3 particle_start_m{0, 0, 0};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to push frame
  Vec3 angular_velocity_rad_per_s{0, 0, 0};
  double theta_rad = 0;        // rotation about -e_l (counter-clockwise in (s, z): the bottom moves with the substrate)
  FrictionHistory substrate, tip, rolling;
  PushForces forces;
  PushForces previous_forces;  // one accepted step earlier (for the shear interpolation)
  double previous_stage_m = 0;

  // Stepping memory.
  double stage_step_m = 0;     // current quasi-static stage increment
  bool in_event = false;      // inside a slip event
  int event_steps = 0;         // steps the event has taken
  double event_step_s = 0;
  std::uint8_t event_slipping = 0;  // contacts slipping when the event began (bits: substrate, tip, rolling)
  std::uint8_t event_new_slip = 0;  // contacts that began to slip during the event
  bool settling = false;       // the step after an event: it settles the ringing
  MlcpSolution mlcp;           // the last solve (its basis starts the next)

  // The shear point: the first time the substrate slips or the rolling
  // contact gives way (interpolated between steps).
  ShearKind shear = ShearKind::none;
  double shear_stage_m = 0, shear_time_s = 0, shear_zeta_z_m = 0;
  PushForces shear_forces;     // at the step before the contact gave way
  // The substrate's own shear point (Eq. 7.9's y*), also when the rolling
  // contact gave way first.
  bool substrate_sheared = false;
  double substrate_shear_stage_m = 0, substrate_shear_zeta_z_m = 0;
  PushForces substrate_shear_forces;

  // Counters (for tests, benchmarks and faults).
  long quasi_static_steps = 0;
  long events = 0;
  long event_substeps = 0;
  long lcp_pivots = 0;
  long warm_solves = 0;        // steps the previous basis solved (no pivots)
  long regularised_solves = 0;  // 3-D solves redone with the regularised LCP (Sec. 2 of docs/pushing.md)
  long unrefined_solves = 0;   // steps whose basis did not verify on the full system (Schur values kept)
  long rejected_steps = 0;     // quasi-static steps redone shorter or as an event
  long faults = 0;             // LCPs the solver could not solve (none are expected: Sec. 2 of docs/pushing.md)
};

// The state at the contact point (y = 0, Sec. 7.5.4): particle and tip in
// contact at beta with zero net load, contacts sticking, the push along the
// model's direction or along `direction_rad`.
PushState initial_push_state(const PushModel& model);
PushState initial_push_state(const PushModel& model, double direction_rad);

struct PushStepReport {
  int quasi_static_steps = 0;
  int events = 0;
  bool fault = false;
};

// Advance by dt_s with the stage moving at stage_velocity along e_s
// (signed; 0 holds the stage still). A slip event's step is not cut: the
// clock may end up to one event step past dt_s, and the next call gives
// that time back. No allocation, no exceptions.
PushStepReport step_push(const PushModel& model, PushState& state, double dt_s,
                         double stage_velocity_m_per_s) noexcept;

// What the thesis plots (Figs. 7.13, 7.14) and a display draws.
struct PushSample {
  double time_s = 0;
  double stage_m = 0;
  double zeta_y_m = 0;        // e_b . u
  double zeta_z_m = 0;        // e_n . u (the measured normal deflection)
  double zeta_lateral_m = 0;  // e_X . u (the lateral, torsional deflection)
  double particle_y_m = 0;    // particle centre, lab, from its start, along e_s
  double particle_z_m = 0;
  double particle_lateral_m = 0;  // along e_l
  double theta_rad = 0;
  double beta_tilde_rad = 0;
  double pushed_m = 0;        // particle displacement on the sample along the push: y_s - y
  PushForces forces;
  std::uint8_t substrate_slipping = 0, tip_slipping = 0, rolling_slipping = 0;
};
PushSample observe(const PushModel& model, const PushState& state) noexcept;

}  // namespace telenano::physics
