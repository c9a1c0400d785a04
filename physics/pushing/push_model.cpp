// Building the pushing model's constants from a parameter set (Sec. 7.3).
#include "physics/pushing/push_model.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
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

}  // namespace

double PushContact::normal_force_N(double separation_m) const noexcept {
  const double h = std::max(separation_m, forces.a0_m);
  const bool meniscus = h <= forces.break_m;
  return surface_forces(forces, h, meniscus).total_N;
}

double PushContact::hertz_load_N(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  return stiffness_scale * 4.0 / 3.0 * reduced_modulus_Pa * std::sqrt(radius_m) * d * std::sqrt(d);
}

double PushContact::hertz_stiffness_N_per_m(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  return stiffness_scale * 2.0 * reduced_modulus_Pa * std::sqrt(radius_m * d);
}

double PushContact::overlap_m(double load) const noexcept {
  if (!(load > 0)) return 0.0;
  const double k = stiffness_scale * 4.0 / 3.0 * reduced_modulus_Pa * std::sqrt(radius_m);
  return std::pow(load / k, 2.0 / 3.0);
}

double PushContact::contact_radius_m(double hertz_load) const noexcept {
  if (!(hertz_load > 0)) return 0.0;
  return std::cbrt(3.0 * radius_m * hertz_load / (4.0 * reduced_modulus_Pa));
}

double PushContact::contact_radius_at_overlap_m(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  // P_H = s (4/3) E* sqrt(R) d^(3/2) and a^3 = 3 R P_H/(4 E*) give a = s^(1/3) sqrt(R d).
  return std::cbrt(stiffness_scale) * std::sqrt(radius_m * d);
}

double PushContact::tangential_stiffness_N_per_m(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  return stiffness_scale * 8.0 * shear_modulus_Pa * std::sqrt(radius_m * d);
}

double PushContact::tilting_stiffness_N_m_per_rad(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  const double a = std::sqrt(radius_m * d);
  return stiffness_scale * 4.0 / 3.0 * reduced_modulus_Pa * a * a * a;
}

double PushContact::twisting_stiffness_N_m_per_rad(double d) const noexcept {
  if (!(d > 0)) return 0.0;
  const double a = std::sqrt(radius_m * d);
  return stiffness_scale * 16.0 / 3.0 * shear_modulus_Pa * a * a * a;
}

double PushModel::weakening_distance_m(const PushContact& c, double hertz_load_N) const noexcept {
  if (slip_weakening_m > 0) return slip_weakening_m;
  return std::max(c.contact_radius_m(hertz_load_N), 1e-12);
}

double torque_balance_ratio(double b) { return std::cos(b) / (1.0 + std::sin(b)); }

PushFrame push_frame(const PushModel& m, double phi) noexcept {
  PushFrame f;
  f.direction_rad = phi;
  // Columns: e_s, e_l, e_z in the cantilever frame.
  const double s = std::sin(phi), c = std::cos(phi);
  Eigen::Matrix3d r;
  r << -s, -c, 0.0,  //
      c, -s, 0.0,    //
      0.0, 0.0, 1.0;
  f.stage_axis = r.col(0);
  f.compliance_m_per_N = r.transpose() * m.cantilever_compliance_m_per_N * r;
  f.stiffness_N_per_m = f.compliance_m_per_N.inverse();
  const double ca = std::cos(m.tilt_rad), sa = std::sin(m.tilt_rad);
  f.beam_axis = r.transpose() * Vec3(0.0, ca, sa);
  f.normal_axis = r.transpose() * Vec3(0.0, -sa, ca);
  f.lateral_axis = r.transpose() * Vec3(1.0, 0.0, 0.0);
  const double couple = std::abs(f.compliance_m_per_N(0, 1)) + std::abs(f.compliance_m_per_N(2, 1));
  f.planar = couple <= 1e-12 * f.compliance_m_per_N.norm();
  if (!f.planar && m.options.condense_lateral) {
    // No lateral force: (s, z) sees the inverse of its compliance block.
    const Eigen::Matrix3d& c = f.compliance_m_per_N;
    Eigen::Matrix2d block;
    block << c(0, 0), c(0, 2), c(2, 0), c(2, 2);
    const Eigen::Matrix2d k = block.inverse();
    f.stiffness_N_per_m.setZero();
    f.stiffness_N_per_m(0, 0) = k(0, 0), f.stiffness_N_per_m(0, 2) = k(0, 1);
    f.stiffness_N_per_m(2, 0) = k(1, 0), f.stiffness_N_per_m(2, 2) = k(1, 1);
    f.stiffness_N_per_m(1, 1) = 1.0 / c(1, 1);
    f.planar = f.condensed = true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(f.stiffness_N_per_m, Eigen::EigenvaluesOnly);
  f.soft_period_s = 2 * pi * std::sqrt(m.mass_kg / eig.eigenvalues().minCoeff());
  f.stiff_period_s = 2 * pi * std::sqrt(m.mass_kg / eig.eigenvalues().maxCoeff());
  return f;
}

double push_direction_rad(const Vec2& d, double cantilever_angle_rad) noexcept {
  // Away from the base: -(sin a, -cos a).
  const Vec2 away(-std::sin(cantilever_angle_rad), std::cos(cantilever_angle_rad));
  return std::atan2(away.x() * d.y() - away.y() * d.x(), away.dot(d));
}

Vec2 push_direction_on_sample(double phi, double cantilever_angle_rad) noexcept {
  const double a = cantilever_angle_rad + phi;  // "away from the base" turned by phi
  return Vec2(-std::sin(a), std::cos(a));
}

Deflections deflections_of_displacement(const PushFrame& f, const Vec3& u_in) noexcept {
  Vec3 u = u_in;
  if (f.condensed) {
    // The lateral deflection the in-plane force makes: u_l = C_ls F_s + C_lz F_z.
    const Vec3 force = f.stiffness_N_per_m * Vec3(u.x(), 0.0, u.z());
    u.y() = f.compliance_m_per_N(1, 0) * force.x() + f.compliance_m_per_N(1, 2) * force.z();
  }
  return {f.beam_axis.dot(u), f.normal_axis.dot(u), f.lateral_axis.dot(u)};
}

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
  m.contact_normal = Vec2(std::cos(m.contact_angle_rad), std::sin(m.contact_angle_rad));
  m.contact_tangent = Vec2(-std::sin(m.contact_angle_rad), std::cos(m.contact_angle_rad));

  // Cantilever: Eq. 3.3 in its own frame, tilted by alpha (Sec. 3.3).
  CantileverGeometry g;
  g.width_m = p.cantilever.length_x_m;
  g.length_m = p.cantilever.length_y_m;
  g.tip_height_m = p.cantilever.length_z_m;
  g.thickness_m = p.cantilever.thickness_m;
  const ComplianceCoefficients cc = compliance_coefficients(g);
  m.k_c_N_per_m = p.cantilever.stiffness_N_per_m;
  m.c1 = cc.c1;
  m.c2 = cc.c2;
  m.c3 = cc.c3;
  m.cantilever_compliance_m_per_N = compliance_matrix_tilted(g, m.k_c_N_per_m, m.tilt_rad);
  if (options.cantilever == PushCantilever::diagonal) {
    Eigen::Matrix3d own = Eigen::Matrix3d::Zero();
    own(0, 0) = cc.c1, own(1, 1) = cc.c2, own(2, 2) = 1.0;
    const double ca = std::cos(m.tilt_rad), sa = std::sin(m.tilt_rad);
    Eigen::Matrix3d r;
    r << 1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca;
    m.cantilever_compliance_m_per_N = r * own * r.transpose() / m.k_c_N_per_m;
  }
  CantileverMode mode;
  mode.stiffness_N_per_m = p.cantilever.stiffness_N_per_m;
  mode.resonance_Hz = p.cantilever.resonance_Hz;
  mode.quality_factor = p.cantilever.quality_factor;
  m.mass_kg = effective_mass_kg(mode);
  m.damping_N_s_per_m = damping_N_s_per_m(mode);

  // The push at the set's direction, and its (s, z) plane for the closed forms.
  m.frame = push_frame(m, deg(p.pushing.direction_deg));
  const Eigen::Matrix3d& c3 = m.frame.compliance_m_per_N;
  m.compliance_m_per_N << c3(0, 0), c3(0, 2), c3(2, 0), c3(2, 2);
  m.stiffness_N_per_m = m.compliance_m_per_N.inverse();
  m.beam_axis = Vec2(m.frame.beam_axis.x(), m.frame.beam_axis.z());
  m.normal_axis = Vec2(m.frame.normal_axis.x(), m.frame.normal_axis.z());

  // The particle.
  m.particle_mass_kg = p.particle.density_kg_per_m3 * 4.0 / 3.0 * pi * std::pow(m.particle_radius_m, 3);
  m.particle_inertia_kg_m2 = 0.4 * m.particle_mass_kg * m.particle_radius_m * m.particle_radius_m;

  // Contacts (Eq. 7.4, 7.5 with the Derjaguin radius, Eq. 7.3).
  auto fill = [&](PushContact& c, const SurfaceForceParams& f, double radius, double E1, double nu1, double E2,
                  double nu2) {
    c.forces = f;
    c.radius_m = radius;
    c.reduced_modulus_Pa = reduced_modulus_Pa(E1, nu1, E2, nu2);
    c.shear_modulus_Pa = mindlin_shear_modulus_Pa(E1, nu1, E2, nu2);
    c.adhesion_N = -surface_forces(f, f.a0_m, true).total_N;
    c.stiffness_scale = options.contact_stiffness_scale;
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

  m.length_scale_m = std::min(m.weakening_distance_m(m.substrate, m.substrate.adhesion_N),
                              m.weakening_distance_m(m.tip, std::max(m.tip.adhesion_N, 1e-3 * m.substrate.adhesion_N)));
  return m;
}

}  // namespace telenano::physics
