// The condition checker (physics/pushing/push_conditions.hpp).
#include "physics/pushing/push_conditions.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "physics/core/json_fields.hpp"
#include "physics/pushing/push_static.hpp"

namespace telenano::physics {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

PushCondition make(std::string name, std::string equation, double lhs, double rhs, bool holds, std::string why) {
  PushCondition c;
  c.name = std::move(name);
  c.equation = std::move(equation);
  c.lhs = lhs;
  c.rhs = rhs;
  c.holds = holds;
  c.why = std::move(why);
  return c;
}

}  // namespace

std::vector<PushCondition> check_push_conditions(const PushModel& m) {
  std::vector<PushCondition> out;
  const double b = m.contact_angle_rad, sb = std::sin(b), cb = std::cos(b);
  const double a_ta = m.tip.adhesion_N, a_as = m.substrate.adhesion_N;
  const double mu_as = m.substrate.mu_static, mu_ta = m.tip.mu_static;
  const double tau = torque_balance_ratio(b);

  // Eq. 7.1 (non-contact): the tip's attraction F_ta = A_ta neither lifts
  // nor drags the particle held by F_as = A_as and f_as = mu_as^s A_as.
  out.push_back(make("7.1_no_lift", "F_ta sin(beta) <= F_as (Eq. 7.1)", a_ta * sb, a_as, a_ta * sb <= a_as,
                     "tip-particle attraction " + num(a_ta) + " N at beta lifts with " + num(a_ta * sb) +
                         " N against the particle-substrate attraction " + num(a_as) + " N"));
  out.push_back(make("7.1_no_drag", "f_as = mu_as^s F_as >= F_ta cos(beta) (Eq. 7.1)", mu_as * a_as, a_ta * cb,
                     mu_as * a_as >= a_ta * cb,
                     "static friction " + num(mu_as * a_as) + " N against the sideways pull " + num(a_ta * cb) + " N"));

  // Eq. 7.2 (contact): the push can reach the shear point. With the moment
  // balance of the particle, f_ta = tau F_ta, the horizontal push
  // F_ta cos b - f_ta sin b = tau F_ta must exceed mu_as^s (A_as + F_ta).
  {
    const ShearPoint s = free_shear_point(m);
    out.push_back(make("7.2_shear_reachable", "f_as <= F_ta cos(beta) - f_ta sin(beta) at finite F_ta (Eq. 7.2)", mu_as,
                       tau, s.exists,
                       s.exists ? "the substrate shears at F_ta* = " + num(s.tip_normal_N) + " N, f_as* = " +
                                      num(s.shear_force_N) + " N (mu_as^s = " + num(mu_as) + " < tau = " + num(tau) + ")"
                                : "mu_as^s = " + num(mu_as) + " >= tau(beta) = " + num(tau) +
                                      ": the push presses the particle down faster than it shears it (jam)"));
    out.push_back(make("7.2_tip_holds_moment", "f_ta = tau(beta) F_ta <= mu_ta^s (F_ta + A_ta)", tau, mu_ta,
                       tau <= mu_ta,
                       tau <= mu_ta ? "the tip friction supplies the moment f_as R_a: the particle can slide"
                                    : "mu_ta^s = " + num(mu_ta) + " < tau = " + num(tau) +
                                          ": the tip slips on the particle before the substrate shears, so the "
                                          "particle turns (rolls) unless its rolling resistance holds"));
  }

  // Eq. 7.6 and 7.7: Eq. 7.1 with F_ta = 4 pi gamma_ta R~ and F_as =
  // 4 pi gamma_L R_a; the printed 1/2 is the gamma_L -> gamma_L/2 of Eq. 7.3.
  {
    const double half = m.params.pushing.derjaguin_gamma == DerjaguinGammaRule::halve ? 0.5 : 1.0;
    const double rhs = half * m.reduced_radius_m * sb;
    out.push_back(make("7.6", "R_a > c R~ sin(beta), c = 1/2 with gamma_L/2 (Eq. 7.6)", m.particle_radius_m, rhs,
                       m.particle_radius_m > rhs,
                       "R~ = " + num(m.reduced_radius_m) + " m < R_a always: a sharp tip cannot lift the particle"));
    const double lower = eq_7_7_lower_bound(b, m.particle_radius_m, m.tip_radius_m);
    out.push_back(make("7.7", "mu_as^s >= cos(beta) / (2 (1 + R_a/R_t)) (Eq. 7.7)", mu_as, lower, mu_as >= lower,
                       "lower bound " + num(lower) + " for R_a = " + num(m.particle_radius_m) + " m, R_t = " +
                           num(m.tip_radius_m) + " m, beta = " + num(b * 180 / std::numbers::pi) +
                           " deg (the printed 0.014/0.35 have swapped R_a labels and assume beta ~ 20 deg)"));
  }

  // Eq. 7.10: lower bound (7.7) <= mu_as^s <= (k_y cot a + k_z tan a)/(k_y - k_z).
  {
    const double ky = model_k_y(m), kz = model_k_z(m);
    const double upper = eq_7_10_upper_bound(ky, kz, m.tilt_rad);
    const double lower = eq_7_7_lower_bound(b, m.particle_radius_m, m.tip_radius_m);
    out.push_back(make("7.10", "cos(beta)/(2(1 + R_a/R_t)) <= mu_as^s <= (k_y cot(alpha) + k_z tan(alpha))/(k_y - k_z)",
                       mu_as, upper, lower <= mu_as && mu_as <= upper,
                       "window [" + num(lower) + ", " + num(upper) + "] from k_y = " + num(ky) + " N/m, k_z = " +
                           num(kz) + " N/m, alpha = " + num(m.tilt_rad * 180 / std::numbers::pi) +
                           " deg (computed; the printed 3.45 does not follow from these inputs)"));
  }
  return out;
}

json::Value conditions_json(const std::vector<PushCondition>& conditions) {
  json::Value out = json::Object{};
  const json::Fields<PushCondition> fields = {TELENANO_JSON_MEMBERS(PushCondition, holds, lhs, rhs, equation, why)};
  for (const auto& c : conditions) out[c.name] = json::object(c, fields);
  return out;
}

}  // namespace telenano::physics
