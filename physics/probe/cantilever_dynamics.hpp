// Stepping the point-mass cantilever against a tip–sample force, two ways.
//
// Dynamic (Eq. 3.6, 6.8): m ḧ = −k_c (h − z) − c (ḣ − ż) + F(h) − b(h) ḣ,
// with h the tip gap, z the base gap (the gap of the undeflected tip; the
// deflection is ζ = h − z), m = m_c*, c = 2 m_c* b_c. Over each substep the
// force is linearised about the substep's start, F ≈ F_n + F'_n (h − h_n),
// the base moves linearly, and the resulting linear ODE is solved exactly by
// a 4×4 matrix exponential (an exponential Rosenbrock–Euler step). So the
// free and the in-contact cantilever ring and decay exactly at any step,
// however stiff (f_r = 100–400 kHz against 1–100 kHz outer steps), and the
// substeps are only as small as the force's nonlinearity demands: the local
// error estimate is the linearisation error of the force at the substep's
// middle and end times the oscillator's compliance over the substep. See
// docs/physics.md, "Cantilever dynamics", for the scheme and its accuracy.
//
// Quasi-static: the equilibrium k_c (h − z) = F(h) that the tip reaches by
// gradient flow from where it was, i.e. the first root of
// G(h) = k_c (h − z) − F(h) met when h moves downhill from its last value.
// In one dimension the gradient flow is monotone, so this is the branch the
// tip follows; when the branch ends (a fold, dF/dh = k_c) or the force jumps,
// the same search carries on to the next stable branch and reports a jump.
//
// Both are allocation-free and noexcept: the real-time loop calls them.
#pragma once

#include "physics/forces/tip_sample_force.hpp"
#include "physics/probe/cantilever.hpp"

namespace telenano::physics {

struct CantileverState {
  double gap_m = 0.0;             // h: tip apex above the undeformed surface
  double gap_rate_m_per_s = 0.0;  // ḣ (0 in quasi-static use)
  InteractionState interaction;
  double next_substep_s = 0.0;    // dynamic stepper's memory (0: start large)
};

// ζ = h − z (Eq. 3.6: ζ = h + z − L in the thesis' coordinates).
inline double deflection_m(const CantileverState& s, double base_gap_m) { return s.gap_m - base_gap_m; }

// Energy terms accumulated over dynamic steps (Simpson's rule per substep).
// Balance: actuator + interaction work = Δ(stored) + damping losses.
struct EnergyLedger {
  double actuator_work_J = 0.0;     // −∫ (k_c ζ + c ζ̇) ż dt: what the stage puts in
  double interaction_work_J = 0.0;  // ∫ F ḣ dt: done on the tip by the sample force
  double damping_loss_J = 0.0;      // ∫ c ζ̇² dt
  double interaction_damping_loss_J = 0.0;  // ∫ b ḣ² dt
};

struct DynamicStepOptions {
  double max_substep_s = 0.0;  // 0: bounded only by the error control and the step
  // Longest substep as a phase of the local oscillation, ω_loc · dt with
  // ω_loc = √(max(k_c, k_c − F')/m): 0 for none. Needed only when the energy
  // ledger must be accurate (Simpson's rule per substep: relative error
  // ≈ (2 ω_loc dt)⁴/2880, 4e-5 at 0.3 rad).
  double max_substep_phase_rad = 0.0;
  double tolerance_m = 1e-12;  // local error bound on h per substep
  int max_substeps = 100000;   // tried substeps; beyond, the tip is settled quasi-statically (flagged)
};

struct DynamicStepReport {
  int substeps = 0;
  int rejected = 0;
  bool substep_limit_hit = false;  // the step ended in a quasi-static settle
  bool fault = false;  // a non-finite force or state: the state was left as it was
};

struct EquilibriumOptions {
  double tolerance_m = 1e-15;  // bracket width at which the root is taken
  int max_evaluations = 2000;
};

struct EquilibriumReport {
  bool converged = false;
  bool jumped = false;  // the branch ended (fold) or the force jumped on the way
  int evaluations = 0;
};

class CantileverDynamics {
 public:
  explicit CantileverDynamics(const CantileverMode& p);

  const CantileverMode& params() const { return params_; }
  double mass_kg() const { return mass_kg_; }
  double damping_N_s_per_m() const { return damping_; }

  // Advance by dt_s while the base gap moves linearly from base_start_m to
  // base_end_m. Optionally accumulates the energy terms.
  DynamicStepReport step(const TipSampleForce& force, double base_start_m, double base_end_m, double dt_s,
                         CantileverState& state, const DynamicStepOptions& options = {},
                         EnergyLedger* ledger = nullptr) const noexcept;

  // Move the tip to its quasi-static equilibrium at base gap base_gap_m,
  // starting from state.gap_m (gap rate set to 0).
  EquilibriumReport settle(const TipSampleForce& force, double base_gap_m, CantileverState& state,
                           const EquilibriumOptions& options = {}) const noexcept;

  // ½ m ḣ² + ½ k_c ζ²: kinetic plus cantilever elastic energy.
  double stored_energy_J(const CantileverState& state, double base_gap_m) const noexcept;

 private:
  CantileverMode params_;
  double mass_kg_;
  double damping_;
  double omega_;
};

}  // namespace telenano::physics
