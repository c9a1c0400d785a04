// Closed forms of the pushing model (physics/pushing/push_static.hpp).
#include "physics/pushing/push_static.hpp"

#include <cmath>
#include <limits>

namespace telenano::physics {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// zeta (beam, normal, lateral) of a force in the push plane on the tip:
// u = C F with the full 3 x 3 compliance (the lateral force is zero).
Deflections deflections(const PushModel& m, const Vec2& f) {
  return deflections_of_displacement(m.frame, m.frame.compliance_m_per_N * Vec3(f.x(), 0.0, f.y()));
}

void deflections(const PushModel& m, const Vec2& f, double& zeta_y, double& zeta_z) {
  const Deflections d = deflections(m, f);
  zeta_y = d.zeta_y_m;
  zeta_z = d.zeta_z_m;
}

// Stage travel per unit tip normal force of the free static phase with
// rigid contacts (docs/pushing.md): u = F C (n + tau t), the particle stays
// on the substrate and in contact, both contacts stick, so
// P_Y = u.n / cos b and s = P_Y (1 + sin b) + u.t.
double free_stage_per_newton(const PushModel& m, double tau) {
  const Vec2 n = m.contact_normal, t = m.contact_tangent;
  const Vec2 cv = m.compliance_m_per_N * (n + tau * t);
  const double b = m.contact_angle_rad;
  return cv.dot(n) * (1.0 + std::sin(b)) / std::cos(b) + cv.dot(t);
}

}  // namespace

double eq_7_9_shear_point_m(double mu, double a, double ky, double kz, double al) {
  const double c = std::cos(al), s = std::sin(al);
  const double den = ky * c * c + kz * s * s - mu * s * c * (ky - kz);
  return den > 0 ? mu * a / den : inf;
}

double eq_7_10_upper_bound(double ky, double kz, double al) {
  return (ky / std::tan(al) + kz * std::tan(al)) / (ky - kz);
}

double eq_7_7_lower_bound(double b, double ra, double rt) { return std::cos(b) / (2.0 * (1.0 + ra / rt)); }

double model_k_y(const PushModel& m) { return m.k_c_N_per_m / m.c2; }
double model_k_z(const PushModel& m) { return m.k_c_N_per_m; }

ShearPoint locked_shear_point(const PushModel& m) {
  // u = y e_s: F = y K e_s (K the full 3 x 3 stiffness); the substrate
  // shears when the horizontal force reaches mu (A + F_z).
  ShearPoint r;
  const double mu = m.substrate.mu_static, a = m.substrate.adhesion_N;
  const Vec3 k = m.frame.stiffness_N_per_m.col(0);  // K e_s
  const double den = std::hypot(k.x(), k.y()) - mu * k.z();
  if (!(den > 0)) return r;
  r.exists = true;
  r.stage_m = mu * a / den;
  const Vec3 f = r.stage_m * k;
  r.tip_normal_N = f.x() * m.contact_normal.x() + f.z() * m.contact_normal.y();
  r.tip_friction_N = f.x() * m.contact_tangent.x() + f.z() * m.contact_tangent.y();
  r.shear_force_N = std::hypot(f.x(), f.y());
  r.substrate_load_N = a + f.z();
  const Deflections d = deflections_of_displacement(m.frame, r.stage_m * Vec3(1, 0, 0));
  r.zeta_y_m = d.zeta_y_m;
  r.zeta_z_m = d.zeta_z_m;
  r.zeta_lateral_m = d.zeta_lateral_m;
  return r;
}

ShearPoint free_shear_point(const PushModel& m) {
  ShearPoint r;
  const double tau = torque_balance_ratio(m.contact_angle_rad);
  const double mu = m.substrate.mu_static, a = m.substrate.adhesion_N;
  if (!(mu < tau)) return r;  // jammed: the push only presses the particle down
  r.exists = true;
  r.tip_normal_N = mu * a / (tau - mu);
  r.tip_friction_N = tau * r.tip_normal_N;
  r.shear_force_N = tau * r.tip_normal_N;
  r.substrate_load_N = a + r.tip_normal_N;
  r.stage_m = r.tip_normal_N * free_stage_per_newton(m, tau);
  const Vec2 f = r.tip_normal_N * (m.contact_normal + tau * m.contact_tangent);
  deflections(m, f, r.zeta_y_m, r.zeta_z_m);
  r.zeta_lateral_m = deflections(m, f).zeta_lateral_m;
  return r;
}

SteadyState sliding_steady_state(const PushModel& model, double beta_rad) {
  PushModel m = model;
  if (beta_rad >= 0) {
    m.contact_angle_rad = beta_rad;
    m.contact_normal = Vec2(std::cos(beta_rad), std::sin(beta_rad));
    m.contact_tangent = Vec2(-std::sin(beta_rad), std::cos(beta_rad));
  }
  SteadyState r;
  r.regime = SteadyRegime::sliding;
  const double tau = torque_balance_ratio(m.contact_angle_rad);
  const double mu = m.substrate.mu_kinetic, a = m.substrate.adhesion_N;
  if (!(mu < tau)) {
    r.why = "mu_as^k >= tau(beta): the push jams";
    return r;
  }
  r.tip_normal_N = mu * a / (tau - mu);
  r.tip_friction_N = tau * r.tip_normal_N;
  r.substrate_friction_N = r.tip_friction_N;
  r.substrate_load_N = a + r.tip_normal_N;
  r.force_on_tip_N = r.tip_normal_N * (m.contact_normal + tau * m.contact_tangent);
  deflections(m, r.force_on_tip_N, r.zeta_y_m, r.zeta_z_m);
  const Vec2 u = m.compliance_m_per_N * r.force_on_tip_N;
  r.particle_y_m = u.dot(m.contact_normal) / std::cos(m.contact_angle_rad);
  const double tip_limit = m.tip.mu_static * (r.tip_normal_N + m.tip.adhesion_N);
  r.valid = r.tip_friction_N <= tip_limit;
  r.why = r.valid ? "the tip holds f_ta = tau F_ta" : "the tip cannot hold f_ta = tau F_ta: the particle rolls";
  return r;
}

SteadyState rolling_steady_state(const PushModel& m) {
  SteadyState r;
  r.regime = SteadyRegime::rolling;
  const double b = m.contact_angle_rad, cb = std::cos(b), sb = std::sin(b);
  const double muk = m.tip.mu_kinetic, at = m.tip.adhesion_N, ra = m.particle_radius_m;
  const double den = cb - muk * (1.0 + sb);
  if (!(den > 0)) {
    r.why = "mu_ta^k (1 + sin b) >= cos b: the tip friction stops the rotation";
    return r;
  }
  // g(N) = N cos b - f_ta (1 + sin b) - M_r(P_H(N)) / R_a is increasing in N
  // (M_r grows like P_H^(4/3), slower than N for R_a >> a); bisect its root.
  auto load_of = [&](double n) { return m.substrate.adhesion_N + n * sb + muk * (n + at) * cb; };
  auto g = [&](double n) {
    const double p = load_of(n);
    const double mr = m.rolling_fraction * m.substrate.contact_radius_m(p) * p;
    return n * cb - muk * (n + at) * (1.0 + sb) - mr / ra;
  };
  double lo = 0, hi = 1e-9;
  while (g(hi) < 0 && hi < 1.0) hi *= 2;
  if (g(hi) < 0) {
    r.why = "no rolling solution below 1 N";
    return r;
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  const double n = 0.5 * (lo + hi);
  r.tip_normal_N = n;
  r.tip_friction_N = muk * (n + at);
  r.substrate_load_N = load_of(n);
  r.rolling_moment_N_m = m.rolling_fraction * m.substrate.contact_radius_m(r.substrate_load_N) * r.substrate_load_N;
  r.substrate_friction_N = r.tip_friction_N + r.rolling_moment_N_m / ra;
  r.force_on_tip_N = n * m.contact_normal + r.tip_friction_N * m.contact_tangent;
  deflections(m, r.force_on_tip_N, r.zeta_y_m, r.zeta_z_m);
  const Vec2 u = m.compliance_m_per_N * r.force_on_tip_N;
  r.particle_y_m = u.dot(m.contact_normal) / cb;
  r.valid = r.substrate_friction_N <= m.substrate.mu_static * r.substrate_load_N;
  r.why = r.valid ? "the substrate contact sticks while the tip slides" : "the substrate slides too";
  return r;
}

double eq_7_12_tip_normal_N(const PushModel& m) {
  const double b = m.contact_angle_rad, cb = std::cos(b), sb = std::sin(b);
  const double mas = m.substrate.mu_kinetic, mta = m.tip.mu_kinetic;
  const double den = cb / (1.0 + sb) - mas * (mta * cb + sb);
  if (!(den > 0)) return inf;
  return mas * (mta * cb * m.tip.adhesion_N + m.substrate.adhesion_N) / den;
}

RegimePrediction predict_regime(const PushModel& m) {
  RegimePrediction r;
  const double tau = torque_balance_ratio(m.contact_angle_rad);
  const SteadyState roll = rolling_steady_state(m);
  if (m.tip.mu_static < tau && roll.valid && !m.options.lock_rotation) {
    r.behaviour = "rolling";
    r.reason = "mu_ta^s < tau(beta): the tip cannot supply the moment that keeps the particle from turning, and the "
               "substrate contact holds while it rolls";
    return r;
  }
  const ShearPoint shear = free_shear_point(m);
  if (!shear.exists) {
    r.behaviour = "stuck";
    r.reason = "mu_as^s >= tau(beta): pushing presses the particle into the substrate faster than it shears it";
    return r;
  }
  // Slip weakening at the substrate against the structure it unloads:
  // stage travel per tip normal force g, so df_as/d(slip) = (tau - mu_k)/g.
  const double g = free_stage_per_newton(m, tau);
  const double load = shear.substrate_load_N;
  const double d_c = m.weakening_distance_m(m.substrate, load);
  r.weakening_rate_N_per_m = (m.substrate.mu_static - m.substrate.mu_kinetic) * load / d_c;
  r.system_stiffness_N_per_m = (tau - m.substrate.mu_kinetic) / g;
  if (r.weakening_rate_N_per_m > r.system_stiffness_N_per_m) {
    r.behaviour = "stick-slip";
    r.reason = "the substrate friction weakens, (mu_s - mu_k) P_H / d_c, faster than the cantilever unloads";
  } else {
    r.behaviour = "sliding";
    r.reason = "the tip holds the moment and the substrate friction weakens slower than the cantilever unloads";
  }
  return r;
}

}  // namespace telenano::physics
