// Force curves of the thesis' parameter sets with the contact models of
// physics/contact/contact.hpp: jump-in against the vdW instability, pull-off
// against each model's own curve under a spring, the unloading slope
// against the series stiffness, the energy of a hysteretic contact, the
// unloading curves for several sample moduli (Figs. 6.9, 6.10), and the
// calibration of S (Fig. 3.5) from a simulated curve.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "physics/forces/tip_sample_law.hpp"
#include "physics/params/dynamics_params.hpp"
#include "physics/probe/force_curve.hpp"
#include "tests/common/preset_params.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

Params preset(const std::string& name, const std::string& overrides = "") {
  return test_util::preset_params(name, overrides);
}

// Adhesion from the contact model only: no capillary, a negligible Hamaker
// constant (its smallest allowed value) with the Lennard-Jones form, which
// vanishes at a0.
const char* kContactOnly = "liquid_surface_tension_J_per_m2=0,hamaker_J=1e-22";

// The pull-off a spring k_c measures on the model's fixed-grip curve: the
// base gap z(a) = a0 − δ(a) − P(a)/k_c has its maximum where the branch
// ends under the spring (dP/dδ = −k_c); the force there is the pull-off.
double spring_pulloff_N(const ContactModel& m, double a0, double k_c) {
  double best_z = -1e300, best_P = 0;
  const double a_hi = 3.0 * m.contact_radius_zero_load_m();
  for (int i = 1; i <= 200000; ++i) {
    const ContactPoint p = m.at_contact_radius(a_hi * i / 200000.0);
    const double z = a0 - p.penetration_m - p.load_N / k_c;
    if (z > best_z) best_z = z, best_P = p.load_N;
  }
  return best_P;
}

}  // namespace

TEST(ForceCurveModels, JumpInOfThesis634MatchesTheVdwInstability) {
  // Sec. 6.3.4: Si tip (R = 30 nm) on Au, H = 2.03e-19 J; the bare
  // sphere–flat law (Eq. 6.1), capillary and electrostatics off, k_c = 8.
  const Params p = preset("thesis-6.3.4", "vdw_form=inverse-square,liquid_surface_tension_J_per_m2=0,contact_potential_V=0");
  for (const ContactModelKind kind : {ContactModelKind::hertz, ContactModelKind::dmt, ContactModelKind::md}) {
    const TipSampleLaw law(p, kind);
    const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, force_curve_options(p, ForceCurveMode::quasi_static));
    const double h_jump = std::cbrt(p.interaction.hamaker_J * p.tip.radius_m / (3.0 * p.cantilever.stiffness_N_per_m));
    // The cut-off taper (80–100 nm) and the jump's 1e-15 m bisection are
    // far below this tolerance.
    EXPECT_NEAR(c.summary.jump_in_z_m, 1.5 * h_jump, 1e-5 * h_jump) << contact_model_name(kind);
    EXPECT_NEAR(h_jump, 0.633e-9, 0.001e-9);  // (2.03e-19 · 30e-9 / 24)^(1/3)
  }
}

TEST(ForceCurveModels, PulloffIsTheContactModelsUnderTheCantilever) {
  for (const ContactModelKind kind : {ContactModelKind::dmt, ContactModelKind::jkr, ContactModelKind::md}) {
    const Params p = preset("thesis-si-si", kContactOnly);
    const TipSampleLaw law(p, kind);
    ForceCurveOptions o = force_curve_options(p, ForceCurveMode::quasi_static);
    const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, o);
    const ContactModel& m = law.contact_model();
    const double expected = spring_pulloff_N(m, law.contact_gap_m(), p.cantilever.stiffness_N_per_m);
    // 1e-3: the scan of the model's curve (2e5 points) and the MD table (1e-7).
    EXPECT_NEAR(c.summary.pulloff_N, expected, 1e-3 * std::abs(expected)) << m.name();
    // A soft cantilever measures nearly the load-controlled pull-off
    // (DMT: exactly −2πwR; JKR −1.5πwR; MD between).
    EXPECT_NEAR(c.summary.pulloff_N, m.pulloff_N(), 0.02 * std::abs(m.pulloff_N())) << m.name();
  }
}

TEST(ForceCurveModels, UnloadingSlopeIsTheSeriesStiffness) {
  // In contact F = P(δ) and z = a0 − δ − F/k_c: the curve's slope is
  // k_c k_s/(k_c + k_s) with k_s = dP/dδ. The expected fit is computed on
  // the model's own curve at the same base gaps and the same window.
  const Params p = preset("thesis-si-si", kContactOnly);
  for (const ContactModelKind kind : {ContactModelKind::hertz, ContactModelKind::jkr, ContactModelKind::md}) {
    const TipSampleLaw law(p, kind);
    const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, force_curve_options(p, ForceCurveMode::quasi_static));
    const double k_c = p.cantilever.stiffness_N_per_m, a0 = law.contact_gap_m(), fmax = c.summary.max_load_N;
    double sz = 0, sf = 0, szz = 0, szf = 0;
    int n = 0;
    for (const ForceCurvePoint& q : c.points) {
      if (!q.retract || !q.in_contact || q.F_N < 0.5 * fmax) continue;
      // The model's load at this base gap: solve a0 − δ(P) − P/k_c = z for P.
      double lo = 0.4 * fmax, hi = 1.1 * fmax;
      for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double z = a0 - law.contact_model().at_load(mid).penetration_m - mid / k_c;
        (z > q.z_m ? lo : hi) = mid;
      }
      const double f = 0.5 * (lo + hi);
      sz += q.z_m, sf += f, szz += q.z_m * q.z_m, szf += q.z_m * f, ++n;
    }
    ASSERT_GT(n, 100);
    const double expected = -(szf / n - sz / n * sf / n) / (szz / n - sz / n * sz / n);
    EXPECT_NEAR(c.summary.contact_slope_N_per_m, expected, 1e-4 * expected) << contact_model_name(kind);
    EXPECT_LT(c.summary.contact_slope_N_per_m, k_c);  // softer than the cantilever alone
  }
}

TEST(ForceCurveModels, HystereticContactOnlyDissipates) {
  // The thesis' Si–Si set as it is (capillary meniscus, MD contact): run
  // dynamically through a short cycle that closes (it starts and ends on
  // the meniscus plateau, beyond the −60 nN pull-off at 7.7 nm). Energy
  // closes, and the sample force does net negative work: the contact
  // hysteresis dissipates (ContactForceRule in tip_sample_law.hpp).
  Params p = preset("thesis-si-si", "force_curve_start_gap_m=9e-9,force_curve_max_load_N=10e-9,force_curve_step_m=1e-11");
  const TipSampleLaw law(p, ContactModelKind::md);
  ForceCurveOptions o = force_curve_options(p, ForceCurveMode::dynamic);
  o.max_substep_phase_rad = 0.3;
  const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, o);
  const EnergyLedger& e = c.summary.energy;
  const double in = e.actuator_work_J + e.interaction_work_J;
  const double out = c.summary.stored_energy_change_J + e.damping_loss_J + e.interaction_damping_loss_J;
  // 2e-3: Simpson's rule across the substeps where the force law jumps
  // (contact made and broken) errs by about the jump times the substep's Δh.
  EXPECT_NEAR(in, out, 2e-3 * e.actuator_work_J);
  EXPECT_LT(e.interaction_work_J, -0.01 * e.actuator_work_J);
  EXPECT_GT(c.summary.hysteresis_J, 0.0);
}

TEST(ForceCurveModels, LiteralEq36JoinWouldPumpEnergy) {
  // Why the surface forces stay on in contact (tip_sample_law.hpp): with
  // Eq. 3.6 read literally the meniscus outside the contact (−27 nN) pulls
  // harder than MD's adhesion inside (−24 nN), so the tip bounces at the
  // contact edge and the sample does net positive work — here far more than
  // the stage puts in.
  Params p = preset("thesis-si-si", "force_curve_start_gap_m=9e-9,force_curve_max_load_N=10e-9,force_curve_step_m=2e-11");
  const TipSampleLaw literal(p, ContactModelKind::md, {ContactForceRule::contact_only});
  ForceCurveOptions o = force_curve_options(p, ForceCurveMode::dynamic);
  o.max_substep_phase_rad = 0.3;
  const ForceCurve c = simulate_force_curve(cantilever_mode(p), literal, o);
  EXPECT_GT(c.summary.energy.interaction_work_J, 10.0 * std::abs(c.summary.energy.actuator_work_J));
}

TEST(ForceCurveModels, StifferSamplesGiveSteeperUnloadingCurves) {
  // Figs. 6.9/6.10: the larger E_s, the larger the unloading slope, toward
  // the rigid-surface line k_c.
  double last = 0;
  for (const char* e_s : {"1e9", "10e9", "50e9", "169e9", "1e12"}) {
    const Params p = preset("thesis-si-si", std::string(kContactOnly) + ",sample_youngs_modulus_Pa=" + e_s);
    const TipSampleLaw law(p, ContactModelKind::md);
    const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, force_curve_options(p, ForceCurveMode::quasi_static));
    EXPECT_GT(c.summary.contact_slope_N_per_m, last) << e_s;
    EXPECT_LT(c.summary.contact_slope_N_per_m, p.cantilever.stiffness_N_per_m) << e_s;
    last = c.summary.contact_slope_N_per_m;
  }
  EXPECT_GT(last, 0.95 * 8.0);
}

TEST(ForceCurveModels, CalibrationRecoversSFromASimulatedCurve) {
  // Fig. 3.5: the amplifier output along a simulated force curve on Si with
  // the S = 0.033 µm/V electronics of Sec. 6.7.1. The calibration sees the
  // deflection follow the stage as k_series/k_c, so it returns
  // S k_c / k_series: a few per cent high on Si, exactly so.
  const Params p = preset("thesis-6.7.1", "force_curve_max_load_N=300e-9");
  const TipSampleLaw law(p, ContactModelKind::md);
  const ForceCurve c = simulate_force_curve(cantilever_mode(p), law, force_curve_options(p, ForceCurveMode::quasi_static));
  const DeflectionElectronicsParams el = deflection_electronics(p);
  std::vector<double> z, v;
  for (const ForceCurvePoint& q : c.points) {
    if (q.retract) continue;  // the approach branch, as in Fig. 3.5
    z.push_back(q.z_m);
    v.push_back(read_deflection(el, q.zeta_m).output_V);
  }
  const ScaleCalibration cal = calibrate_scale(z, v);
  const double s_true = p.electronics.sensitivity_m_per_V;
  EXPECT_NEAR(true_scale_m_per_V(el), s_true, 1e-15);
  EXPECT_GT(cal.scale_m_per_V, s_true);
  EXPECT_LT(cal.scale_m_per_V, 1.05 * s_true);
  // ... and by the factor the unloading slope gives (measured 1.019 vs
  // 1.017: the two fits use different windows of a slightly curved line).
  EXPECT_NEAR(cal.scale_m_per_V / s_true, p.cantilever.stiffness_N_per_m / c.summary.contact_slope_N_per_m, 0.005);
}
