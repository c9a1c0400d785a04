// Approach–retract force curves: the jump to contact against the analytic
// instability, quasi-static against dynamic, and the energy bookkeeping of
// the dynamic curve.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/core/error.hpp"
#include "physics/probe/force_curve.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

// Sphere–flat van der Waals (Eq. 6.1, F = −H R/(6 h²)) out of contact; in
// contact (h ≤ a0) a DMT-like repulsion that continues it: the vdW force at
// a0 plus (4/3) E* √R δ^{3/2}, δ = a0 − h. Conservative and single-valued:
// the only hysteresis comes from the cantilever's instabilities.
class VdwSphereFlat final : public TipSampleForce {
 public:
  double hamaker_J = 2.03e-19, radius_m = 30e-9, a0_m = 0.198e-9, reduced_modulus_Pa = 60e9;
  InteractionSample evaluate(double h, const InteractionState&) const noexcept override {
    const double c = hamaker_J * radius_m / 6.0;
    if (h > a0_m) return {-c / (h * h), 2.0 * c / (h * h * h), 0.0};
    const double d = a0_m - h, k = 4.0 / 3.0 * reduced_modulus_Pa * std::sqrt(radius_m);
    return {-c / (a0_m * a0_m) + k * d * std::sqrt(d), -1.5 * k * std::sqrt(d), 0.0};
  }
  double contact_gap_m() const noexcept override { return a0_m; }
};

}  // namespace

TEST(ForceCurve, JumpInMatchesTheVdwInstability) {
  // The tip leaves its branch where dF/dh = k_c: H R/(3 h³) = k_c, so
  // h_jump = (H R/(3 k_c))^{1/3}, and there ζ = F/k_c = −h_jump/2, so the
  // base gap is z_jump = 1.5 h_jump.
  const VdwSphereFlat law;
  for (double k_c : {1.0, 8.0, 40.0}) {
    ForceCurveOptions o;
    o.start_gap_m = 10e-9;
    o.step_m = 10e-12;
    o.max_load_N = 20e-9;
    const ForceCurve c = simulate_force_curve({k_c, 150e3, 100.0}, law, o);
    const double h_jump = std::cbrt(law.hamaker_J * law.radius_m / (3.0 * k_c));
    ASSERT_FALSE(std::isnan(c.summary.jump_in_z_m));
    // The bisection locates the fold to ~1e-15 m; the fold is flat in h
    // (h − h_jump ∝ √(z − z_jump)), so h is good only to ~√(1e-15 · h).
    EXPECT_NEAR(c.summary.jump_in_z_m, 1.5 * h_jump, 1e-6 * h_jump) << "k_c " << k_c;
    EXPECT_NEAR(c.summary.jump_in_gap_m, h_jump, 2e-3 * h_jump) << "k_c " << k_c;
  }
}

TEST(ForceCurve, QuasiStaticCurveIsOnTheEquilibriumLine) {
  // Every point of the quasi-static curve satisfies k_c (h − z) = F(h).
  const VdwSphereFlat law;
  ForceCurveOptions o;
  o.start_gap_m = 5e-9;
  o.step_m = 20e-12;
  const ForceCurve c = simulate_force_curve({8.0, 150e3, 100.0}, law, o);
  ASSERT_GT(c.points.size(), 100u);
  for (const ForceCurvePoint& p : c.points) {
    const double f = law.evaluate(p.h_m, {}).force_N;
    ASSERT_NEAR(p.F_N, f, 1e-6 * 50e-9) << "z " << p.z_m;
  }
  // One jump in, one jump out, and the hysteresis is the area between them.
  ASSERT_EQ(c.jumps.size(), 2u);
  EXPECT_GT(c.summary.hysteresis_J, 0.0);
}

TEST(ForceCurve, DynamicAgreesWithQuasiStaticAtLowSpeed) {
  const VdwSphereFlat law;
  const CantileverMode cantilever{8.0, 150e3, 30.0};
  ForceCurveOptions o;
  o.start_gap_m = 5e-9;
  o.max_load_N = 20e-9;
  o.step_m = 10e-12;
  o.speed_m_per_s = 1e-6;
  const ForceCurve qs = simulate_force_curve(cantilever, law, o);
  o.mode = ForceCurveMode::dynamic;
  const ForceCurve dy = simulate_force_curve(cantilever, law, o);
  // The jump-in of the dynamic run is where contact is first made, a little
  // after the fold (the tip needs a few periods to fall); at 1 µm/s the base
  // moves ~1e-11 m meanwhile.
  EXPECT_NEAR(dy.summary.jump_in_z_m, qs.summary.jump_in_z_m, 0.02 * qs.summary.jump_in_z_m);
  EXPECT_NEAR(dy.summary.pulloff_N, qs.summary.pulloff_N, 0.01 * std::abs(qs.summary.pulloff_N));
  EXPECT_NEAR(dy.summary.contact_slope_N_per_m, qs.summary.contact_slope_N_per_m,
              0.01 * qs.summary.contact_slope_N_per_m);
  EXPECT_NEAR(dy.summary.hysteresis_J, qs.summary.hysteresis_J, 0.01 * qs.summary.hysteresis_J);
}

TEST(ForceCurve, DynamicEnergyBookkeepingCloses) {
  // Work in (stage + sample force) = change of stored energy + damping loss.
  // The law is conservative, so over the closed cycle the sample force does
  // no net work and all the hysteresis is dissipated by the damping during
  // the ring-downs after the jumps.
  const VdwSphereFlat law;
  ForceCurveOptions o;
  o.mode = ForceCurveMode::dynamic;
  o.start_gap_m = 5e-9;  // beyond the pull-off (≈ 3.4 nm): the cycle closes
  o.max_load_N = 20e-9;
  o.step_m = 10e-12;
  o.speed_m_per_s = 1e-6;
  o.max_substep_phase_rad = 0.3;  // Simpson's rule per substep good to ~4e-5
  const ForceCurve c = simulate_force_curve({8.0, 150e3, 30.0}, law, o);
  const EnergyLedger& e = c.summary.energy;
  const double in = e.actuator_work_J + e.interaction_work_J;
  const double out = c.summary.stored_energy_change_J + e.damping_loss_J + e.interaction_damping_loss_J;
  ASSERT_GT(e.damping_loss_J, 1e-17);
  // Tolerance 1e-4 of the loss: quadrature (~4e-5) plus the integrator's
  // local errors (1e-15 m per substep) summed over the ring-downs.
  EXPECT_NEAR(in, out, 1e-4 * e.damping_loss_J);
  EXPECT_NEAR(e.interaction_work_J, 0.0, 1e-4 * e.damping_loss_J);
  EXPECT_NEAR(c.summary.stored_energy_change_J, 0.0, 1e-4 * e.damping_loss_J);  // back at rest
  // And the loss is the area of the quasi-static loop (the tip's slow
  // tracking between the jumps dissipates next to nothing at 1 µm/s).
  o.mode = ForceCurveMode::quasi_static;
  const ForceCurve qs = simulate_force_curve({8.0, 150e3, 30.0}, law, o);
  EXPECT_NEAR(e.damping_loss_J, qs.summary.hysteresis_J, 0.01 * qs.summary.hysteresis_J);
}

// The work a dynamic curve takes is known before it starts (f0 x travel /
// speed periods): a 10 MHz cantilever (5e5 periods here, an hour of
// integration) is refused at once with the reason; the substep budget stops
// what the estimate misses.
TEST(ForceCurve, DynamicWorkIsBoundedAndRefusedWithTheReason) {
  const VdwSphereFlat law;
  ForceCurveOptions o;
  o.mode = ForceCurveMode::dynamic;
  o.start_gap_m = 5e-9;
  o.max_load_N = 20e-9;
  o.step_m = 10e-12;
  o.speed_m_per_s = 1e-6;
  // 2 (5 nm + 20 nN / 8 N/m) / 1 µm/s = 15 ms: 1e7 Hz gives 1.5e5 periods.
  try {
    simulate_force_curve({8.0, 1e7, 1e6}, law, o);
    FAIL() << "1.5e5 periods accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("about 150000 oscillation periods"), std::string::npos) << e.what();
  }
  // 150 kHz: 2250 periods, within the bound; a tiny substep budget stops it.
  o.max_total_substeps = 1000;
  try {
    simulate_force_curve({8.0, 150e3, 30.0}, law, o);
    FAIL() << "ran past its substep budget";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1000 integration substeps"), std::string::npos) << e.what();
  }
}
