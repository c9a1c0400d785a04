// Non-contact forces: the equations of thesis Sec. 6.3 and 7.3.1 in their
// ERRATA-corrected form. docs/physics.md lists each with its derivation.
#include "physics/forces/surface_forces.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/contact/contact.hpp"

namespace telenano::physics {

double kelvin_radius_m(double relative_humidity) {
  // Sec. 6.3.2: r1 = -0.54 nm / ln(P/P_s); ERRATA: natural logarithm.
  if (relative_humidity <= 0) return 0;
  return -0.54e-9 / std::log(relative_humidity);
}

double hamaker_combined_J(double tip_J, double liquid_J, double sample_J) {
  // Sec. 6.3.1: H = sqrt((H_tip - H_liquid)(H_sample - H_liquid)).
  const double product = (tip_J - liquid_J) * (sample_J - liquid_J);
  return product > 0 ? std::sqrt(product) : 0.0;
}

double lennard_jones_sigma_m(double a0_m) { return std::pow(30.0, 1.0 / 6.0) * a0_m; }

double lennard_jones_force_minimum_m(double a0_m) {
  // d/dh (1/h^2 - a0^6/h^8) = 0  ->  h^6 = 4 a0^6.
  return std::pow(4.0, 1.0 / 6.0) * a0_m;
}

double jkr_meniscus_break_length_m(double radius_m, double surface_tension_J_per_m2, double K_Pa) {
  return 0.132 * std::pow(6 * std::numbers::pi * std::sqrt(radius_m) * surface_tension_J_per_m2 / K_Pa, 2.0 / 3.0);
}

namespace {

SurfaceForceParams common(const Params& p) {
  SurfaceForceParams s;
  s.hamaker_J = p.interaction.hamaker_J;
  s.a0_m = p.interaction.interatomic_distance_m;
  s.vdw_form = p.interaction.vdw_form;
  s.roughness_m = p.sample.roughness_m;
  s.cutoff_m = p.interaction.cutoff_m;
  s.cutoff_width_m = p.interaction.cutoff_width_m;
  s.surface_tension_J_per_m2 = p.environment.liquid_surface_tension_J_per_m2;
  s.kelvin_radius_m = p.environment.kelvin_radius_m;
  s.film_thickness_m = p.environment.liquid_film_thickness_m;
  s.formation_m = p.environment.meniscus_formation_distance_m;
  s.break_m = p.environment.meniscus_break_distance_m;
  s.threshold_m = p.electrostatic.threshold_m;
  return s;
}

}  // namespace

SurfaceForceParams tip_sample_forces(const Params& p) {
  SurfaceForceParams s = common(p);
  s.radius_m = p.tip.radius_m;
  s.contact_potential_V = p.electrostatic.contact_potential_V;
  s.area_m2 = p.electrostatic.area_m2;
  s.reduced_modulus_Pa = reduced_modulus_Pa(p.tip.youngs_modulus_Pa, p.tip.poisson_ratio,
                                            p.sample.youngs_modulus_Pa, p.sample.poisson_ratio);
  return s;
}

SurfaceForceParams tip_particle_forces(const Params& p) {
  SurfaceForceParams s = common(p);
  const double rt = p.tip.radius_m, ra = p.particle.radius_m;
  s.radius_m = rt * ra / (rt + ra);  // Derjaguin R~ (Eq. 7.3)
  if (p.pushing.derjaguin_gamma == DerjaguinGammaRule::halve) s.surface_tension_J_per_m2 *= 0.5;
  s.contact_potential_V = p.electrostatic.contact_potential_V;
  s.area_m2 = 4 * std::numbers::pi * s.radius_m * s.kelvin_radius_m;  // S = 4 pi R^ r1 (Sec. 6.3.3)
  s.roughness_m = 0;  // the particle is smooth (Eq. 6.3 is the sample's roughness)
  s.reduced_modulus_Pa = reduced_modulus_Pa(p.tip.youngs_modulus_Pa, p.tip.poisson_ratio,
                                            p.particle.youngs_modulus_Pa, p.particle.poisson_ratio);
  return s;
}

SurfaceForceParams particle_substrate_forces(const Params& p) {
  SurfaceForceParams s = common(p);
  s.radius_m = p.particle.radius_m;
  s.contact_potential_V = p.particle.substrate_contact_potential_V;
  s.area_m2 = 4 * std::numbers::pi * p.particle.radius_m * s.kelvin_radius_m;  // S = 4 pi R_a r1
  s.reduced_modulus_Pa = reduced_modulus_Pa(p.particle.youngs_modulus_Pa, p.particle.poisson_ratio,
                                            p.sample.youngs_modulus_Pa, p.sample.poisson_ratio);
  return s;
}

double cutoff_factor(const SurfaceForceParams& s, double h_m) {
  if (h_m >= s.cutoff_m) return 0.0;
  const double start = s.cutoff_m - s.cutoff_width_m;
  if (h_m <= start || s.cutoff_width_m <= 0) return 1.0;
  const double x = (s.cutoff_m - h_m) / s.cutoff_width_m;  // 0 at the cut-off, 1 at its start
  return x * x * (3 - 2 * x);
}

double vdw_force_N(const SurfaceForceParams& s, double h_m) {
  const double h = std::max(h_m, 0.01 * s.a0_m);
  const double inv_h2 = 1.0 / (h * h);
  // Eq. 6.1: -F0 sigma^2/h^2 = -H R/(6 h^2); Eq. 6.2 adds +F0 sigma^8/(30 h^8)
  // = H R a0^6/(6 h^8) with sigma^6 = 30 a0^6.
  double shape = inv_h2;
  if (s.vdw_form == VdwForm::lennard_jones) {
    const double r = s.a0_m * s.a0_m * inv_h2;
    shape -= inv_h2 * r * r * r;
  }
  const double roughness = h / (h + 0.5 * s.roughness_m);  // Eq. 6.3
  return -s.hamaker_J * s.radius_m / 6.0 * shape * roughness * cutoff_factor(s, h_m);
}

double capillary_force_N(const SurfaceForceParams& s, double h_m, bool meniscus) {
  if (!meniscus || s.surface_tension_J_per_m2 <= 0) return 0.0;
  const double full = -4 * std::numbers::pi * s.surface_tension_J_per_m2 * s.radius_m;
  const double d = h_m - 2 * s.film_thickness_m;  // D = h - 2e (ERRATA)
  if (d <= 0) return full;
  if (d >= 2 * s.kelvin_radius_m) return 0.0;
  return full * (1 - d / (2 * s.kelvin_radius_m));
}

double electrostatic_force_N(const SurfaceForceParams& s, double h_m) {
  if (s.contact_potential_V == 0 || s.area_m2 <= 0) return 0.0;
  double on = 0;
  if (s.threshold_m > s.a0_m)
    on = std::clamp((h_m - s.a0_m) / (s.threshold_m - s.a0_m), 0.0, 1.0);  // Eq. 6.7 made continuous
  else
    on = h_m >= s.threshold_m ? 1.0 : 0.0;
  if (on == 0) return 0.0;
  const double h = std::max(h_m, 0.01 * s.a0_m);
  return -vacuum_permittivity_F_per_m * s.contact_potential_V * s.contact_potential_V * s.area_m2 / (2 * h * h) *
         on * cutoff_factor(s, h_m);
}

bool meniscus_present(const SurfaceForceParams& s, double h_m, Phase phase) {
  return h_m <= (phase == Phase::approach ? s.formation_m : s.break_m);
}

SurfaceForces surface_forces(const SurfaceForceParams& s, double h_m, bool meniscus) {
  SurfaceForces f;
  f.vdw_N = vdw_force_N(s, h_m);
  f.cap_N = capillary_force_N(s, h_m, meniscus);
  f.el_N = electrostatic_force_N(s, h_m);
  f.total_N = f.vdw_N + f.cap_N + f.el_N;
  return f;
}

SurfaceForces surface_forces(const SurfaceForceParams& s, double h_m, Phase phase) {
  return surface_forces(s, h_m, meniscus_present(s, h_m, phase));
}

double interaction_force_N(const SurfaceForceParams& s, double h_m, bool meniscus) {
  if (h_m >= s.a0_m) return surface_forces(s, h_m, meniscus).total_N;
  const double at_contact = surface_forces(s, s.a0_m, meniscus).total_N;
  const double depth = s.a0_m - h_m;
  return at_contact + 4.0 / 3.0 * s.reduced_modulus_Pa * std::sqrt(s.radius_m) * depth * std::sqrt(depth);
}

}  // namespace telenano::physics
