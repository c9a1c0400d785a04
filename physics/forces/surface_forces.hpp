// Non-contact tip-sample forces (thesis Sec. 6.3, 7.3.1 with ERRATA):
// van der Waals (Eq. 6.1-6.3), capillary (Eq. 6.5 as corrected), electrostatic
// (Eq. 6.6-6.7), the Derjaguin approximation for sphere-sphere pairs (Eq. 7.3)
// and the tip-particle / particle-substrate laws (Eq. 7.4-7.5) made
// continuous. Sign convention: attractive forces are negative; h is the
// separation in m (h > 0 out of contact). Everything here is allocation-free
// and exception-free once the SurfaceForceParams are built, so the real-time
// loop can call it.
#pragma once

#include "physics/params/params.hpp"

namespace telenano::physics {

inline constexpr double vacuum_permittivity_F_per_m = 8.8541878128e-12;

// Kelvin radius r1 = -0.54 nm / ln(P/P_s) (Sec. 6.3.2, natural log per
// ERRATA), water at 20 C; relative_humidity is the fraction in [0, 1).
// 0 at zero humidity.
double kelvin_radius_m(double relative_humidity);

// Combining rule with a liquid layer (Sec. 6.3.1):
// H = sqrt((H_tip - H_liquid)(H_sample - H_liquid)). Negative products
// (a repulsive vdW pair) give 0 here; see docs/physics.md.
double hamaker_combined_J(double tip_J, double liquid_J, double sample_J);

// Lennard-Jones sigma = 30^(1/6) a0 (Eq. 3.6): the force of Eq. 6.2 is zero
// at h = a0; its minimum (most attractive) is at h = 4^(1/6) a0.
double lennard_jones_sigma_m(double a0_m);
double lennard_jones_force_minimum_m(double a0_m);

// Break length of the meniscus from JKR (Sec. 6.3.2, ERRATA K = 4E*/3):
// delta = 0.132 (6 pi sqrt(R) gamma_L / K)^(2/3). Reported, not used as a
// default (it gives sub-Angstrom lengths for stiff pairs; docs/physics.md).
double jkr_meniscus_break_length_m(double radius_m, double surface_tension_J_per_m2, double K_Pa);

// The parameters of one sphere (or Derjaguin sphere pair) against a flat.
struct SurfaceForceParams {
  double radius_m = 0;                 // R_t, or R~ = R_t R_a/(R_t + R_a) (Eq. 7.3)
  double hamaker_J = 0;
  double a0_m = 0;                     // contact distance; sigma = 30^(1/6) a0
  VdwForm vdw_form = VdwForm::lennard_jones;
  double roughness_m = 0;              // b (Eq. 6.3)
  double cutoff_m = 100e-9;            // forces vanish beyond (Sec. 6.3.1)
  double cutoff_width_m = 20e-9;       // C1 taper over [cutoff - width, cutoff]
  double surface_tension_J_per_m2 = 0; // gamma_L as used in Eq. 6.5 (after any Eq. 7.3 halving)
  double kelvin_radius_m = 0;          // r1
  double film_thickness_m = 0;         // e
  double formation_m = 0;              // L_l
  double break_m = 0;                  // delta
  double contact_potential_V = 0;      // U
  double area_m2 = 0;                  // S
  double threshold_m = 0;              // h*
  double reduced_modulus_Pa = 0;       // E* of the pair, for the Hertz branch of Eq. 7.4/7.5
};

// Tip against the flat sample (Ch. 6).
SurfaceForceParams tip_sample_forces(const Params& p);
// Tip against a particle, Derjaguin R~ and E*_ta (Eq. 7.3, 7.5); the
// surface tension is halved only under derjaguin_surface_tension = halve.
SurfaceForceParams tip_particle_forces(const Params& p);
// Particle against the substrate (Eq. 7.4): R_a, E*_as, U_as, S = 4 pi R_a r1.
SurfaceForceParams particle_substrate_forces(const Params& p);

// Smooth cut-off factor in [0, 1]: 1 below cutoff - width, 0 beyond the
// cutoff, 3x^2 - 2x^3 in between (continuous value and slope).
double cutoff_factor(const SurfaceForceParams& s, double h_m);

// Van der Waals force (Eq. 6.1 or 6.2) with the roughness factor h/(h + b/2)
// (Eq. 6.3) and the cut-off. h is clamped to >= a0/100 (the law is singular
// at 0; the contact branch takes over below a0 anyway).
double vdw_force_N(const SurfaceForceParams& s, double h_m);
// Capillary force (Eq. 6.5, ERRATA): -4 pi gamma_L R clamp(1 - D/(2 r1), 0, 1),
// D = h - 2e, when a meniscus is present; 0 otherwise.
double capillary_force_N(const SurfaceForceParams& s, double h_m, bool meniscus);
// Electrostatic force (Eq. 6.6) -eps0 U^2 S / (2 h^2) with the cut-off; the
// step u(h - h*) of Eq. 6.7 is made continuous: a linear ramp from 0 at a0 to
// 1 at h* when h* > a0, a plain step at h* otherwise.
double electrostatic_force_N(const SurfaceForceParams& s, double h_m);

// Capillary hysteresis (Sec. 6.3.2): the meniscus forms when h <= L_l and,
// once formed, breaks only when h > delta. One bool of state.
struct Meniscus {
  bool formed = false;
  // Advance with the current separation; returns whether a meniscus exists.
  bool update(const SurfaceForceParams& s, double h_m) {
    if (!formed && h_m <= s.formation_m) formed = true;
    else if (formed && h_m > s.break_m) formed = false;
    return formed;
  }
};

enum class Phase { approach, retract };
// Stateless meniscus for a monotone sweep: on approach it exists for
// h <= L_l, on retraction (coming from contact) for h <= delta.
bool meniscus_present(const SurfaceForceParams& s, double h_m, Phase phase);

struct SurfaceForces {
  double vdw_N = 0, cap_N = 0, el_N = 0, total_N = 0;
};
// F_non-con = F_vdw + F_cap + F_el (Sec. 6.3).
SurfaceForces surface_forces(const SurfaceForceParams& s, double h_m, bool meniscus);
SurfaceForces surface_forces(const SurfaceForceParams& s, double h_m, Phase phase);

// Eq. 7.4 / 7.5 made continuous (ERRATA; docs/physics.md): for h >= a0 the
// non-contact sum; for h < a0 the non-contact sum at a0 (in the same meniscus
// state) plus the Hertz repulsion (4/3) E* sqrt(R) (a0 - h)^(3/2). With a
// meniscus and a0 <= 2e this is exactly the thesis' contact branch
// -4 pi gamma_L R + Hertz; the force is continuous in h for a fixed state.
double interaction_force_N(const SurfaceForceParams& s, double h_m, bool meniscus);

}  // namespace telenano::physics
