#include "physics/forces/tip_sample_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace telenano::physics {

TipSampleLaw::TipSampleLaw(const Params& p, ContactModelKind kind, const TipSampleLawOptions& options)
    : surface_(tip_sample_forces(p)) {
  const ContactInputs in = contact_inputs(p);
  model_ = make_contact_model(kind, in);
  if (kind == ContactModelKind::md && in.work_J_per_m2 > 0) md_table_ = std::make_unique<MdTable>(in);
  min_penetration_m_ = std::min(0.0, model_->min_penetration_m());
  a_unit_m_ = in.work_J_per_m2 > 0 ? maugis_units(in).a_m : std::sqrt(in.radius_m * surface_.a0_m);
  plus_surface_ = options.rule == ContactForceRule::contact_plus_surface;
  const double pi = std::numbers::pi;
  liquid_damping_coefficient_ = pi * p.environment.liquid_viscosity_Pa_s * p.tip.radius_m;
  if (p.sample.layer_thickness_m > 0)
    sample_damping_per_m_ = pi * p.sample.viscosity_Pa_s * p.tip.radius_m / p.sample.layer_thickness_m;
}

double TipSampleLaw::surface_force_N(double h, bool meniscus) const noexcept {
  return surface_forces(surface_, h, meniscus).total_N;
}

double TipSampleLaw::surface_gradient(double h, bool meniscus) const noexcept {
  const double e = 1e-6 * std::max(std::abs(h), surface_.a0_m) + 1e-15;
  return (surface_force_N(h + e, meniscus) - surface_force_N(h - e, meniscus)) / (2 * e);
}

void TipSampleLaw::contact_load(double delta, double& load, double& stiffness) const noexcept {
  if (!std::isfinite(delta)) {  // a diverged trial step: report it, never hand it to a solver
    load = stiffness = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  delta = std::max(delta, min_penetration_m_);
  if (md_table_) {
    const MdTable::Result r = md_table_->at_penetration(delta);
    load = r.load_N;
    stiffness = std::isfinite(r.stiffness_N_per_m) ? r.stiffness_N_per_m : 1e6;
    return;
  }
  const ContactPoint c = model_->at_penetration(delta);
  load = c.load_N;
  // dP/dδ = (dP/da)/(dδ/da) along the model's curve, by central differences
  // in a (one-sided at a = 0); closed forms for Hertz, DMT and JKR.
  const double a = c.contact_radius_m, e = 1e-6 * (a + a_unit_m_);
  const double lo = std::max(0.0, a - e), hi = a + e;
  const ContactPoint pl = model_->at_contact_radius(lo), ph = model_->at_contact_radius(hi);
  const double dd = ph.penetration_m - pl.penetration_m;
  stiffness = dd > 0 ? (ph.load_N - pl.load_N) / dd : 1e6;
}

InteractionSample TipSampleLaw::evaluate(double h, const InteractionState& s) const noexcept {
  InteractionSample out;
  const double a0 = surface_.a0_m;
  if (s.in_contact) {
    double load = 0, stiffness = 0;
    contact_load(a0 - h, load, stiffness);
    out.force_N = load;
    out.gradient_N_per_m = -stiffness;  // dF/dh = −dP/dδ
    if (plus_surface_) {
      if (h > a0) {  // the stretched neck of JKR/MD: the surface forces at h
        out.force_N += surface_force_N(h, s.meniscus);
        out.gradient_N_per_m += surface_gradient(h, s.meniscus);
      } else {
        out.force_N += surface_force_N(a0, s.meniscus);
      }
    }
    out.damping_N_s_per_m = sample_damping_per_m_ * std::max(0.0, a0 - h);
    return out;
  }
  // Out of contact: the surface forces, dF/dh by central differences.
  out.force_N = surface_force_N(h, s.meniscus);
  out.gradient_N_per_m = surface_gradient(h, s.meniscus);
  const double ll = surface_.formation_m;
  if (s.meniscus && ll > 0 && h < ll) out.damping_N_s_per_m = liquid_damping_coefficient_ * (ll - h) / ll;
  return out;
}

InteractionState TipSampleLaw::advance(const InteractionState& s, double h) const noexcept {
  InteractionState n = s;
  // Meniscus (Sec. 6.3.2): forms at h ≤ L_l, breaks at h > δ_break.
  if (!n.meniscus && h <= surface_.formation_m && surface_.surface_tension_J_per_m2 > 0) n.meniscus = true;
  else if (n.meniscus && h > surface_.break_m) n.meniscus = false;
  // Contact: made at h ≤ a0, held while δ ≥ δ_min.
  if (!n.in_contact && h <= surface_.a0_m) n.in_contact = true;
  else if (n.in_contact && surface_.a0_m - h < min_penetration_m_) n.in_contact = false;
  return n;
}

}  // namespace telenano::physics
