// The tip–sample force law of a parameter set, for the cantilever steppers
// (physics/probe/cantilever_dynamics.hpp) and the force curves: the surface
// forces of physics/forces/surface_forces.hpp out of contact and a contact model of
// physics/contact/contact.hpp in contact, joined as Eq. 3.6 joins them:
//
//   F(h) = F_s(h) = F_vdw + F_cap + F_el                 out of contact
//   F(h) = P_M(δ) + F_s(max(h, a0)),  δ = a0 − h           in contact
//
// with the history the thesis describes: contact is made when h ≤ a0 and
// held on retraction as long as the model has a fixed-grip equilibrium
// (δ ≥ δ_min: 0 for Hertz/DMT, negative for JKR/MD, whose neck stretches);
// the meniscus forms at h ≤ L_l and breaks at h > δ_break (Sec. 6.3.2).
//
// Why the surface forces stay on in contact (ContactForceRule): Eq. 3.6
// read literally switches them off (F = P_M in contact). Then, wherever the
// surface forces just outside the contact are more attractive than the
// model's adhesion just inside it (the thesis' Si–Si set: capillary
// −4πγR = −27 nN against MD's −24 nN), a tip that bounces in and out of
// contact gains energy on every bounce: the force on the way out is less
// attractive than on the way in, ∮F dh > 0. The dynamic simulation shows
// it as a bouncing that grows. With the surface forces kept, the force on
// the way out through the stretched neck (P_M < 0 added) is always more
// attractive than on the way in, so the contact hysteresis only ever
// dissipates; at h ≤ a0 they are frozen at their contact value (the
// Lennard-Jones wall and the 1/h² law are the contact model's business
// there). This is Eq. 7.4/7.5's continuous join, generalised from Hertz to
// any model; docs/physics.md, "Force curves", has the derivation.
// contact_only keeps the literal Eq. 3.6 for comparison.
//
// Damping (Eq. 3.6, ERRATA reading u(L_l − h)): a liquid-layer term
// b_l = π τ_l R (L_l − h)/L_l while a meniscus exists and a0 < h < L_l, and
// a sample term b_s = π τ_s R δ / L_s in contact. Both are 0 when the
// viscosities are 0 (the presets' default).
//
// dF/dh: the contact stiffness from the model's parametric curve (central
// differences in the contact radius, MD from its table), the surface forces
// by central differences in h. evaluate() and advance() allocate nothing.
#pragma once

#include <memory>

#include "physics/contact/contact.hpp"
#include "physics/contact/contact_md_table.hpp"
#include "physics/forces/surface_forces.hpp"
#include "physics/forces/tip_sample_force.hpp"
#include "physics/params/params.hpp"

namespace telenano::physics {

enum class ContactForceRule {
  contact_plus_surface,  // default: P_M(δ) + F_s(max(h, a0)) in contact (dissipative hysteresis)
  contact_only,          // Eq. 3.6 literally: P_M(δ) alone in contact (can pump energy; see above)
};

struct TipSampleLawOptions {
  ContactForceRule rule = ContactForceRule::contact_plus_surface;
};

class TipSampleLaw final : public TipSampleForce {
 public:
  // Throws telenano::InputError when the contact model refuses the inputs.
  TipSampleLaw(const Params& params, ContactModelKind model, const TipSampleLawOptions& options = {});

  InteractionSample evaluate(double gap_m, const InteractionState& s) const noexcept override;
  InteractionState advance(const InteractionState& s, double gap_m) const noexcept override;
  double contact_gap_m() const noexcept override { return surface_.a0_m; }

  const ContactModel& contact_model() const { return *model_; }
  const SurfaceForceParams& surface() const { return surface_; }
  bool adds_surface_forces_in_contact() const { return plus_surface_; }
  // Where contact ends on retraction: h = a0 − δ_min.
  double contact_break_gap_m() const { return surface_.a0_m - min_penetration_m_; }

  // The model's load and contact stiffness dP/dδ at penetration δ on the
  // fixed-grip branch (δ clamped to δ_min).
  void contact_load(double penetration_m, double& load_N, double& stiffness_N_per_m) const noexcept;
  // F_vdw + F_cap + F_el at h with the meniscus as given.
  double surface_force_N(double gap_m, bool meniscus) const noexcept;
  // Its dF/dh, by central differences.
  double surface_gradient(double gap_m, bool meniscus) const noexcept;

 private:
  SurfaceForceParams surface_;
  std::unique_ptr<ContactModel> model_;
  std::unique_ptr<MdTable> md_table_;  // the MD fast path (MD with w > 0)
  bool plus_surface_ = false;
  double min_penetration_m_ = 0;
  double a_unit_m_ = 0;
  double liquid_damping_coefficient_ = 0;  // π τ_l R
  double sample_damping_per_m_ = 0;        // π τ_s R / L_s
};

}  // namespace telenano::physics
