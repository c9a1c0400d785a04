// The dynamic pushing model (thesis Eq. 7.11, with ERRATA and the
// derivations of docs/pushing.md), stepped in time while the stage moves.
//
// Degrees of freedom (sample frame of physics/pushing/push_model.hpp): the tip
// deflection u (2), the particle centre P (2) and its rotation theta.
// The tip carries the cantilever's effective mass m_c* and damping; the
// particle's own inertia (m_a, I0 = 2 m_a R_a^2/5) is 4 orders of magnitude
// smaller and its contact modes ring at ~100 MHz, so it is taken massless:
// at every instant its forces and moment balance (the particle lines of
// Eq. 7.11 with m_a, I0 -> 0).
//
// Three friction contacts, each a state machine stick <-> slip:
//   substrate: particle-substrate sliding, Mindlin spring 8 G* a, limit
//              mu(s) P_H with mu falling from mu_as^s to mu_as^k over the slip
//              s = d_c since it last stuck (slip weakening; it heals when it
//              sticks again),
//   tip:       tip-particle sliding, the same with mu_ta^s, mu_ta^k,
//   rolling:   particle rotation against the substrate, tilting spring
//              (4/3) E* a^3, limit M_r = lambda_r a P_H (docs/pushing.md).
// Sliding, stick-slip and rolling are not chosen: they are what these
// three machines do under the loads.
//
// Stepping: while no contact gives way abruptly the motion is quasi-static
// (V = 1 um/s against MHz modes): each step solves the equilibrium of all
// five coordinates for the next stage position (Newton, return mapping of
// the friction laws), with a step that adapts to the events. When an
// equilibrium ceases to exist (a slip that weakens faster than the
// structure unloads: k_system < (mu_s - mu_k) P_H / d_c), the step is
// redone as a dynamic event: the tip's inertia is integrated explicitly
// (1/40 of its period) until the slip stops and the contacts stick again
// (stick-slip) or for 10 periods; then the quasi-static stepping goes on
// (the remaining ringing, which decays in Q/pi periods, is not resolved).
//
// Real-time use (the live predictive display): build the model once, then
// step_push(model, state, dt, V) advances the state by dt with no
// allocation and no exceptions; observe() gives the quantities to draw.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "physics/pushing/push_model.hpp"

namespace telenano::physics {

// One friction contact's memory.
struct FrictionHistory {
  double force = 0;              // N (substrate: on the particle, +Y; tip: on the tip along +t); N m for rolling
  double slip_since_stick = 0;   // m (rad for rolling) slipped since it last stuck
  double total_slip = 0;         // m (rad) slipped in all
  bool sticking = true;
  int stick_to_slip = 0;         // transitions stick -> slip
};

// The forces of the last solved configuration (thesis names in comments).
struct PushForces {
  double tip_normal_N = 0;         // F_ta: tip-particle normal force (compressive > 0)
  double tip_friction_N = 0;       // f_ta: the tip's tangential force on the particle along -t (Eq. 7.11 sign)
  double substrate_load_N = 0;     // P_H = F_as + A_as: the Hertz load of the substrate contact
  double substrate_normal_N = 0;   // the net normal force on the particle from the substrate (P_H - A_as)
  double substrate_friction_N = 0; // f_as: on the particle, +Y
  double rolling_moment_N_m = 0;   // moment of the rolling contact on the particle
  double tip_load_N = 0;           // P_H of the tip contact
  double contact_angle_rad = 0;    // beta~: angle of the line of centres (Fig. 7.14)
  Vec2 contact_normal{1, 0};       // n~: unit vector from the particle centre to the tip
  double substrate_contact_radius_m = 0;
  double substrate_utilization = 0;  // |f_as| / limit (1 while it slips)
  double rolling_utilization = 0;
  double tip_utilization = 0;
  Vec2 force_on_tip_N{0, 0};
};

// The Newton iteration's kept Jacobian (quasi-static balances, scaled).
struct PushJacobianCache {
  Eigen::Matrix<double, 5, 5> jacobian = Eigen::Matrix<double, 5, 5>::Zero();
  bool valid = false;
  std::uint8_t branches[3] = {0, 0, 0};  // the friction branches it was taken for
};

enum class ShearKind : std::uint8_t { none, substrate, rolling };

struct PushState {
  double time_s = 0;
  double clock_target_s = 0;   // where the running step_push calls have asked the clock to be
  double stage_m = 0;          // y_s: stage travel since contact
  Vec2 tip_m{0, 0};            // u: tip deflection, sample frame
  Vec2 tip_velocity_m_per_s{0, 0};
  Vec2 tip_rest_m{0, 0};       // tip apex centre at u = 0
  Vec2 particle_m{0, 0};       // particle centre (lab)
  Vec2 particle_start_m{0, 0};
  double theta_rad = 0;        // rotation (counter-clockwise: the bottom moves with the substrate)
  FrictionHistory substrate, tip, rolling;
  PushForces forces;
  PushForces previous_forces;  // one accepted step earlier (for the shear interpolation)
  double previous_stage_m = 0;

  // Quasi-static stepping memory.
  double stage_step_m = 0;     // current stage increment
  Eigen::Matrix<double, 5, 1> slope = Eigen::Matrix<double, 5, 1>::Zero();  // d(u, P, R_a theta)/d stage
  PushJacobianCache jacobian;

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
  long newton_iterations = 0;
  long jacobians = 0;          // finite-difference Jacobians taken
  long events = 0;
  long event_substeps = 0;
  long faults = 0;  // steps that found no equilibrium even dynamically
  double skip_m = 0;  // current hold-and-skip length after faults
};

// The state at the contact point (y = 0, Sec. 7.5.4): particle and tip in
// contact at beta with zero load, contacts sticking.
PushState initial_push_state(const PushModel& model);

struct PushStepReport {
  int quasi_static_steps = 0;
  int events = 0;
  bool fault = false;
};

// Advance by dt_s with the stage moving at stage_velocity (signed; 0 holds
// the stage still). A slip event is not cut: it may end up to a few
// microseconds past dt_s, and the next call gives that time back. No
// allocation, no exceptions.
PushStepReport step_push(const PushModel& model, PushState& state, double dt_s,
                         double stage_velocity_m_per_s) noexcept;

// What the thesis plots (Figs. 7.13, 7.14) and a display draws.
struct PushSample {
  double time_s = 0;
  double stage_m = 0;
  double zeta_y_m = 0;        // e_b . u
  double zeta_z_m = 0;        // e_n . u (the measured deflection)
  double particle_y_m = 0;    // particle centre, lab, from its start
  double particle_z_m = 0;
  double theta_rad = 0;
  double beta_tilde_rad = 0;
  double pushed_m = 0;        // particle displacement on the sample along the push: y_s - y
  PushForces forces;
  std::uint8_t substrate_slipping = 0, tip_slipping = 0, rolling_slipping = 0;
};
PushSample observe(const PushModel& model, const PushState& state) noexcept;

}  // namespace telenano::physics
