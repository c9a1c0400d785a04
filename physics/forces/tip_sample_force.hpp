// The tip–sample interaction as the cantilever sees it: a force on the tip
// as a function of the gap h (tip apex above the undeformed sample surface;
// h ≤ a0 is contact, Eq. 3.6) and of a small history state, because the
// force is not single-valued: a JKR or MD contact holds past h = a0 on
// retraction, and a capillary meniscus forms at L_l on approach and breaks
// at a larger gap on retraction (Sec. 6.3.2). Signs follow ERRATA: positive
// is repulsive (pushes the tip away from the sample).
//
// Implementations must be cheap, allocation-free and exception-free in
// evaluate() and advance(): the cantilever steppers call them inside the
// real-time loop.
#pragma once

namespace telenano::physics {

// History of the interaction. Transitions happen only in advance().
struct InteractionState {
  bool in_contact = false;  // on the contact branch (h ≤ a0 made it; breaking ends it)
  bool meniscus = false;    // liquid bridge present
};

struct InteractionSample {
  double force_N = 0.0;            // F(h), + repulsive
  double gradient_N_per_m = 0.0;   // dF/dh (smooth part; jumps of the law are not in it)
  double damping_N_s_per_m = 0.0;  // b ≥ 0: an extra force −b·ḣ (Eq. 3.6 B₀ terms, Eq. 6.8 b_i)
};

class TipSampleForce {
 public:
  virtual ~TipSampleForce() = default;
  // The force at gap h with history s. No side effects.
  virtual InteractionSample evaluate(double gap_m, const InteractionState& s) const noexcept = 0;
  // The history after the gap has moved (continuously) to gap_m from a gap
  // where s held: contact made or broken, meniscus formed or ruptured.
  virtual InteractionState advance(const InteractionState& s, double gap_m) const noexcept {
    (void)gap_m;
    return s;
  }
  // The state of a tip that arrives from far away at gap_m.
  virtual InteractionState initial_state(double gap_m) const noexcept { return advance(InteractionState{}, gap_m); }
  // The contact distance a0: h ≤ a0 is contact (Eq. 3.6).
  virtual double contact_gap_m() const noexcept { return 0.0; }
};

}  // namespace telenano::physics
