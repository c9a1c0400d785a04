// Building the pushing model's constants from a parameter set (Sec. 7.3).
#include "physics/pushing/push_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/contact/contact.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "physics/probe/cantilever.hpp"

namespace telenano::physics {

namespace {

constexpr double pi = std::numbers::pi;

double deg(double d) { return d * pi / 180.0; }

// 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 with G = E / (2 (1 + nu)) (Mindlin;
// ERRATA on k_as* = 8 G* a).
double mindlin_shear_modulus_Pa(double E1, double nu1, double E2, double nu2) {
  const double g1 = E1 / (2 * (1 + nu1)), g2 = E2 / (2 * (1 + nu2));
  return 1.0 / ((2 - nu1) / g1 + (2 - nu2) / g2);
}

Eigen::Matrix2d rotation(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

}  // namespace

double PushContact::normal_force_N(double gap_m) const {
  const double a0 = forces.a0_m;
  if (gap_m >= a0) {
    const bool meniscus = gap_m <= forces.break_m;
    return surface_forces(forces, gap_m, meniscus).total_N;
  }
  return -adhesion_N + hertz_load_N(gap_m);
}

double PushContact::hertz_load_N(double gap_m) const {
  const double depth = forces.a0_m - gap_m;
  if (depth <= 0) return 0.0;
  return stiffness_scale * 4.0 / 3.0 * reduced_modulus_Pa * std::sqrt(radius_m) * depth * std::sqrt(depth);
}

double PushContact::contact_radius_m(double hertz_load) const {
  if (hertz_load <= 0) return 0.0;
  return std::cbrt(3.0 * radius_m * hertz_load / (4.0 * reduced_modulus_Pa));
}

double PushContact::contact_radius_at_gap_m(double gap_m) const {
  const double depth = forces.a0_m - gap_m;
  if (depth <= 0) return 0.0;
  // P_H = s (4/3) E* sqrt(R) d^(3/2) and a^3 = 3 R P_H/(4 E*) give a = s^(1/3) sqrt(R d).
  return radius_scale * std::sqrt(radius_m * depth);
}

double PushContact::tangential_stiffness_N_per_m(double gap_m) const {
  const double depth = forces.a0_m - gap_m;
  if (depth <= 0) return 0.0;
  // a = sqrt(R delta) of the scaled Hertz law; k = 8 G* a, scaled like it.
  return stiffness_scale * 8.0 * shear_modulus_Pa * std::sqrt(radius_m * depth);
}

double hertz_penetration_m(const PushContact& c, double hertz_load_N) {
  if (hertz_load_N <= 0) return 0.0;
  const double k = c.stiffness_scale * 4.0 / 3.0 * c.reduced_modulus_Pa * std::sqrt(c.radius_m);
  return std::pow(hertz_load_N / k, 2.0 / 3.0);
}

double PushModel::weakening_distance_m(const PushContact& c, double hertz_load_N) const {
  if (slip_weakening_m > 0) return slip_weakening_m;
  return std::max(c.contact_radius_m(hertz_load_N), 1e-12);
}

double torque_balance_ratio(double b) { return std::cos(b) / (1.0 + std::sin(b)); }

PushModel make_push_model(const Params& p, const PushOptions& options) {
  PushModel m;
  m.params = p;
  m.options = options;
  if (!(options.contact_stiffness_scale > 0))
    throw InputError("pushing model: contact_stiffness_scale must be > 0");

  m.particle_radius_m = p.particle.radius_m;
  m.tip_radius_m = p.tip.radius_m;
  m.reduced_radius_m = p.tip.radius_m * p.particle.radius_m / (p.tip.radius_m + p.particle.radius_m);
  m.out_of_roundness = p.particle.out_of_roundness;
  m.tilt_rad = deg(p.cantilever.tilt_deg);
  m.contact_angle_rad = deg(p.pushing.contact_angle_deg);
  m.beam_axis = Vec2(std::cos(m.tilt_rad), std::sin(m.tilt_rad));
  m.normal_axis = Vec2(-std::sin(m.tilt_rad), std::cos(m.tilt_rad));
  m.contact_normal = Vec2(std::cos(m.contact_angle_rad), std::sin(m.contact_angle_rad));
  m.contact_tangent = Vec2(-std::sin(m.contact_angle_rad), std::cos(m.contact_angle_rad));

  // Cantilever: Eq. 3.3 in its own frame, rotated by alpha (Sec. 3.3).
  CantileverGeometry g;
  g.width_m = p.cantilever.length_x_m;
  g.length_m = p.cantilever.length_y_m;
  g.tip_height_m = p.cantilever.length_z_m;
  g.thickness_m = p.cantilever.thickness_m;
  const ComplianceCoefficients cc = compliance_coefficients(g);
  m.k_c_N_per_m = p.cantilever.stiffness_N_per_m;
  m.c2 = cc.c2;
  m.c3 = cc.c3;
  Eigen::Matrix2d own;
  if (options.cantilever == PushCantilever::coupled)
    own << cc.c2, cc.c3, cc.c3, 1.0;
  else
    own << cc.c2, 0.0, 0.0, 1.0;
  own /= m.k_c_N_per_m;
  const Eigen::Matrix2d r = rotation(m.tilt_rad);
  m.compliance_m_per_N = r * own * r.transpose();
  m.stiffness_N_per_m = m.compliance_m_per_N.inverse();
  CantileverMode mode;
  mode.stiffness_N_per_m = p.cantilever.stiffness_N_per_m;
  mode.resonance_Hz = p.cantilever.resonance_Hz;
  mode.quality_factor = p.cantilever.quality_factor;
  m.mass_kg = effective_mass_kg(mode);
  m.damping_N_s_per_m = damping_N_s_per_m(mode);

  // Contacts (Eq. 7.4, 7.5 with the Derjaguin radius, Eq. 7.3).
  auto fill = [&](PushContact& c, const SurfaceForceParams& f, double radius, double E1, double nu1, double E2,
                  double nu2) {
    c.forces = f;
    c.radius_m = radius;
    c.reduced_modulus_Pa = reduced_modulus_Pa(E1, nu1, E2, nu2);
    c.shear_modulus_Pa = mindlin_shear_modulus_Pa(E1, nu1, E2, nu2);
    c.adhesion_N = -surface_forces(f, f.a0_m, true).total_N;
    c.stiffness_scale = options.contact_stiffness_scale;
    c.radius_scale = std::cbrt(options.contact_stiffness_scale);
  };
  fill(m.substrate, particle_substrate_forces(p), p.particle.radius_m, p.particle.youngs_modulus_Pa,
       p.particle.poisson_ratio, p.sample.youngs_modulus_Pa, p.sample.poisson_ratio);
  fill(m.tip, tip_particle_forces(p), m.reduced_radius_m, p.tip.youngs_modulus_Pa, p.tip.poisson_ratio,
       p.particle.youngs_modulus_Pa, p.particle.poisson_ratio);
  m.substrate.mu_static = p.pushing.friction_static_particle_substrate;
  m.substrate.mu_kinetic = p.pushing.friction_kinetic_particle_substrate;
  m.tip.mu_static = p.pushing.friction_static_tip_particle;
  m.tip.mu_kinetic = p.pushing.friction_kinetic_tip_particle;
  if (m.substrate.mu_kinetic > m.substrate.mu_static || m.tip.mu_kinetic > m.tip.mu_static)
    throw InputError("pushing model: a kinetic friction coefficient (" +
                     json::format_number(m.substrate.mu_kinetic) + ", " + json::format_number(m.tip.mu_kinetic) +
                     ") exceeds its static one (" + json::format_number(m.substrate.mu_static) + ", " +
                     json::format_number(m.tip.mu_static) + "); mu_k <= mu_s is required");
  if (!(m.substrate.adhesion_N > 0))
    throw InputError(
        "pushing model: the particle-substrate attraction at contact is " + json::format_number(m.substrate.adhesion_N) +
        " N; the particle is not semi-fixed (Sec. 7.2) -- give liquid_surface_tension_J_per_m2 > 0 or a contact "
        "potential");
  if (m.tip.adhesion_N < 0) m.tip.adhesion_N = 0;
  m.slip_weakening_m = p.pushing.slip_weakening_distance_m;
  m.rolling_fraction = p.pushing.rolling_resistance_fraction;
  m.shear_strength_Pa = p.pushing.shear_strength_Pa;
  m.speed_m_per_s = p.pushing.speed_m_per_s;

  m.substrate_gap0_m = m.substrate.forces.a0_m - hertz_penetration_m(m.substrate, m.substrate.adhesion_N);
  m.tip_gap0_m = m.tip.forces.a0_m - hertz_penetration_m(m.tip, m.tip.adhesion_N);

  m.length_scale_m = std::min(m.weakening_distance_m(m.substrate, m.substrate.adhesion_N),
                              m.weakening_distance_m(m.tip, std::max(m.tip.adhesion_N, 1e-3 * m.substrate.adhesion_N)));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m.stiffness_N_per_m);
  m.soft_period_s = 2 * pi * std::sqrt(m.mass_kg / eig.eigenvalues().minCoeff());
  m.stiff_period_s = 2 * pi * std::sqrt(m.mass_kg / eig.eigenvalues().maxCoeff());
  return m;
}

}  // namespace telenano::physics
