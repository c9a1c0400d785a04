// Pushing physics (thesis Sec. 7.2-7.4, ERRATA): the closed forms against
// numbers recomputed from their inputs, the simulator against the closed
// forms in the limits they assume, the behaviours that emerge, and the
// steppable API.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/pushing/push_conditions.hpp"
#include "physics/pushing/push_run.hpp"
#include "physics/pushing/push_static.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

Params preset(const std::string& overrides = "") {
  return load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-7.5.4.json",
                     overrides.empty() ? ParamOverrides{} : parse_overrides(overrides));
}

PushModel model(const std::string& overrides = "", PushOptions o = {}) { return make_push_model(preset(overrides), o); }

PushRun push(const PushModel& m, double distance, double step = 0) {
  PushRunOptions o;
  o.distance_m = distance;
  o.sample_step_m = step;
  return run_push(m, o);
}

// The tip holds the moment (mu_ta >= tau(30 deg) = 0.577) and does not weaken.
const std::string kTipHolds = "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8";

}  // namespace

// ------------------------------------------------------ printed numbers
TEST(PushClosedForms, ThesisNumbersRecomputedFromInputs) {
  const PushModel m = model();
  // k_y = k_c / c2, c2 = 3 (L_z/L_y)^2 with L_z = 6.7 um, L_y = 155 um: the
  // 1427 N/m of Sec. 7.3.3 (to the 3 digits printed).
  EXPECT_NEAR(model_k_y(m), 1427.0, 1.0);
  // Eq. 7.10 upper bound from alpha = 15 deg, k_z = 8, k_y = 1427: 3.75, not
  // the printed 3.45 (ERRATA).
  const double upper = eq_7_10_upper_bound(1427.0, 8.0, 15 * deg);
  EXPECT_NEAR(upper, (1427.0 / std::tan(15 * deg) + 8.0 * std::tan(15 * deg)) / 1419.0, 1e-12);
  EXPECT_NEAR(upper, 3.7546, 1e-3);
  EXPECT_GT(std::abs(upper - 3.45), 0.2);
  // Eq. 7.7 with R_t = 30 nm: the printed 0.014 and 0.35 belong to R_a =
  // 1000 nm and 10 nm respectively, at beta = 20 deg (ERRATA).
  EXPECT_NEAR(eq_7_7_lower_bound(20 * deg, 1000e-9, 30e-9), 0.0137, 5e-4);
  EXPECT_NEAR(eq_7_7_lower_bound(20 * deg, 10e-9, 30e-9), 0.352, 5e-3);
  // tau(beta) = cos b / (1 + sin b) = tan(pi/4 - b/2).
  for (double b : {0.0, 10.0, 30.0, 60.0})
    EXPECT_NEAR(torque_balance_ratio(b * deg), std::tan(std::numbers::pi / 4 - b * deg / 2), 1e-12) << b;
}

TEST(PushClosedForms, ConditionCheckerReportsRecomputedBounds) {
  const auto conditions = check_push_conditions(model());
  auto find = [&](const std::string& name) -> const PushCondition& {
    for (const auto& c : conditions)
      if (c.name == name) return c;
    ADD_FAILURE() << name;
    return conditions.front();
  };
  EXPECT_TRUE(find("7.1_no_lift").holds);
  EXPECT_TRUE(find("7.1_no_drag").holds);
  EXPECT_TRUE(find("7.6").holds);
  EXPECT_NEAR(find("7.7").rhs, std::cos(30 * deg) / (2 * (1 + 1000.0 / 30.0)), 1e-12);
  EXPECT_NEAR(find("7.10").rhs, eq_7_10_upper_bound(model_k_y(model()), 8.0, 15 * deg), 1e-12);
  EXPECT_TRUE(find("7.10").holds);  // 0.0126 <= 0.3 <= 3.75
  // The preset's tip (mu_ta^s = 0.3) cannot supply tau(30 deg) = 0.577.
  EXPECT_FALSE(find("7.2_tip_holds_moment").holds);
  EXPECT_TRUE(find("7.2_shear_reachable").holds);
  // A substrate friction above tau jams the push.
  const auto jam = check_push_conditions(model("friction_static_particle_substrate=0.7"));
  for (const auto& c : jam)
    if (c.name == "7.2_shear_reachable") {
      EXPECT_FALSE(c.holds) << c.why;
    }
}

// ------------------------------------------------------ shear point y*
TEST(PushShearPoint, MatchesEq79InTheThesisLimit) {
  // Eq. 7.8's model: diagonal cantilever (k_y, k_z), the particle does not
  // turn, rigid contacts (Hertz and Mindlin x 1e4: their compliance scales
  // as 1e4^(-2/3), ~1e-3 of the diagonal cantilever's). The tip sticks: its force is
  // within 16 deg of n and mu_ta = 0.3 allows 16.7 deg.
  PushOptions o;
  o.cantilever = PushCantilever::diagonal;
  o.lock_rotation = true;
  o.contact_stiffness_scale = 1e4;
  const PushModel m = model("", o);
  const PushRun run = push(m, 2e-9, 2e-11);
  ASSERT_EQ(run.final_state.shear, ShearKind::substrate);
  const double y_star = eq_7_9_shear_point_m(0.3, m.substrate.adhesion_N, model_k_y(m), model_k_z(m), 15 * deg);
  // 1 %: the remaining contact compliance (1e4 x Hertz) and the step.
  EXPECT_NEAR(run.final_state.shear_stage_m, y_star, 0.01 * y_star);
  // zeta_z* = e_n . C K (y*, 0) = -y* sin(alpha) (the tip moves with the stage).
  EXPECT_NEAR(run.final_state.shear_zeta_z_m, -y_star * std::sin(15 * deg), 0.02 * y_star * std::sin(15 * deg));
}

TEST(PushShearPoint, MatchesTheLockedFormWithTheFullCompliance) {
  // The same with the coupled compliance of Eq. 3.3: y* = mu A/(K_YY - mu K_ZY).
  // Contacts x 1e6 (the tip contact's Mindlin spring is ~400 N/m; x 1e4 would
  // still be 3 % of the 5500 N/m the coupled cantilever has along Y).
  PushOptions o;
  o.lock_rotation = true;
  o.contact_stiffness_scale = 1e6;
  const PushModel m = model(kTipHolds, o);
  const ShearPoint closed = locked_shear_point(m);
  ASSERT_TRUE(closed.exists);
  const PushRun run = push(m, 4 * closed.stage_m, closed.stage_m / 100);
  ASSERT_EQ(run.final_state.shear, ShearKind::substrate);
  EXPECT_NEAR(run.final_state.shear_stage_m, closed.stage_m, 0.01 * closed.stage_m);
}

TEST(PushShearPoint, FreeParticleShearsAtTheTorqueBalancedForce) {
  // A particle free to turn (no rolling resistance) with a tip that holds:
  // f_ta = tau F_ta, the substrate carries A + F_ta and shears at
  // F_ta* = mu A / (tau(beta~) - mu). A stiff cantilever (200 N/m) keeps the
  // contact angle near beta.
  const PushModel m = model(kTipHolds + ",rolling_resistance_fraction=0,cantilever_stiffness_N_per_m=200");
  const PushRun run = push(m, 400e-9, 0.5e-9);
  ASSERT_EQ(run.final_state.shear, ShearKind::substrate);
  const PushForces& f = run.final_state.shear_forces;
  const double tau = torque_balance_ratio(f.contact_angle_rad);
  const double mu = 0.3, a = m.substrate.adhesion_N;
  // 2 %: the last quasi-static step before the shear is up to 1 % below it.
  EXPECT_NEAR(f.tip_normal_N, mu * a / (tau - mu), 0.02 * mu * a / (tau - mu));
  EXPECT_NEAR(f.tip_friction_N, tau * f.tip_normal_N, 0.01 * tau * f.tip_normal_N);  // the moment balance
  EXPECT_NEAR(f.substrate_load_N, a + f.tip_normal_N, 0.01 * a);                   // P_H = A + F_ta
}

// ------------------------------------------------------ steady states
TEST(PushSteadyState, SlidingMatchesCorrectedEq712) {
  // No rolling resistance (the thesis' I0 theta'' = (f_as - f_ta) R_a with
  // theta'' = 0) and a tip that holds: f_ta = f_as and
  // F_ta = mu_k A / (tau - mu_k) at the settled contact angle.
  const PushModel m = model(kTipHolds +
                            ",rolling_resistance_fraction=0,friction_static_particle_substrate=0.1,"
                            "friction_kinetic_particle_substrate=0.07");
  const PushRun run = push(m, 1e-6);
  EXPECT_EQ(run.motion.behaviour, PushBehaviour::sliding);
  const PushSample last = run.history.back();
  const SteadyState ss = sliding_steady_state(m, last.beta_tilde_rad);
  ASSERT_TRUE(ss.valid) << ss.why;
  EXPECT_NEAR(last.forces.tip_normal_N, ss.tip_normal_N, 1e-3 * ss.tip_normal_N);
  EXPECT_NEAR(last.forces.tip_friction_N, ss.tip_friction_N, 1e-3 * ss.tip_friction_N);
  EXPECT_NEAR(last.forces.substrate_friction_N, ss.substrate_friction_N, 1e-3 * ss.substrate_friction_N);
  // zeta = C F (Eq. 7.12, first two lines).
  EXPECT_NEAR(last.zeta_z_m, ss.zeta_z_m, 2e-3 * std::abs(ss.zeta_z_m));
  EXPECT_NEAR(last.zeta_y_m, ss.zeta_y_m, 2e-3 * std::abs(ss.zeta_y_m));
  // Eq. 7.12 as printed takes mu_ta^k in the z balance: it agrees only when
  // mu_ta^k cos b + sin b = 1 and the tip adhesion is ignored.
  const PushModel m2 = model(kTipHolds + ",rolling_resistance_fraction=0,friction_kinetic_particle_substrate=0.3");
  EXPECT_GT(std::abs(eq_7_12_tip_normal_N(m2) - sliding_steady_state(m2).tip_normal_N),
            0.1 * sliding_steady_state(m2).tip_normal_N);
}

TEST(PushSteadyState, RollingMatchesTheRollingBalance) {
  // Tip friction 0.2 < tau: the particle rolls on its substrate contact at
  // M_r while the tip slides at mu_ta^k (no weakening, so it rolls smoothly).
  const PushModel m = model("friction_static_tip_particle=0.2,friction_kinetic_tip_particle=0.2");
  const PushRun run = push(m, 1e-6);
  EXPECT_EQ(run.motion.behaviour, PushBehaviour::rolling);
  const SteadyState ss = rolling_steady_state(m);
  ASSERT_TRUE(ss.valid) << ss.why;
  const PushSample last = run.history.back();
  // 5 %: beta~ has moved from beta and the closed form keeps beta.
  EXPECT_NEAR(last.forces.tip_normal_N, ss.tip_normal_N, 0.05 * ss.tip_normal_N);
  EXPECT_NEAR(std::abs(last.forces.rolling_moment_N_m), ss.rolling_moment_N_m, 0.05 * ss.rolling_moment_N_m);
  EXPECT_NEAR(run.motion.rolled_m, run.motion.pushed_m, 0.01 * run.motion.pushed_m);  // rolls without slip
}

// ------------------------------------------------------ emergent behaviours
TEST(PushBehaviours, EmergeFromFrictionAndAdhesion) {
  // Rolling: the preset. mu_ta^s = 0.3 < tau(30 deg) = 0.577, so the tip
  // cannot supply the moment f_as R_a and the particle turns on its substrate
  // contact (mu_ta^s > mu_ta^k makes the tip stick-slip on it as it rolls).
  {
    const PushRun r = push(model(), 1e-6);
    EXPECT_EQ(r.motion.behaviour, PushBehaviour::rolling);
    EXPECT_GT(r.motion.tip_restarts, 10);
  }
  // Sliding: a tip that holds the moment and a low substrate friction
  // (0.1/0.07); slip weakening over the contact radius (~28 nm) is slower,
  // (mu_s - mu_k) P_H / d_c ~ 2 N/m, than the cantilever unloads.
  {
    const PushRun r = push(model(kTipHolds + ",friction_static_particle_substrate=0.1,"
                                             "friction_kinetic_particle_substrate=0.07"),
                           1e-6);
    EXPECT_EQ(r.motion.behaviour, PushBehaviour::sliding);
    EXPECT_LT(r.motion.rolled_m, 0.05 * r.motion.pushed_m);
  }
  // Stick-slip: the same tip, a larger static excess (0.15/0.05) lost over
  // 1 nm: (mu_s - mu_k) P_H / d_c ~ 200 N/m against a few N/m of unloading.
  {
    const PushRun r = push(model(kTipHolds + ",friction_static_particle_substrate=0.15,"
                                             "friction_kinetic_particle_substrate=0.05,"
                                             "friction_slip_weakening_distance_m=1e-9"),
                           1.5e-6);
    EXPECT_EQ(r.motion.behaviour, PushBehaviour::stick_slip);
    EXPECT_GE(r.motion.substrate_restarts, 5);
  }
  // Jammed for sliding: mu_as^s = 0.7 above tau(beta) (Eq. 7.2 fails), so
  // pushing presses the particle down faster than it shears it; the
  // substrate never slips, the particle can only turn (dragging the tip).
  {
    const PushRun r = push(model(kTipHolds + ",friction_static_particle_substrate=0.7,"
                                             "friction_kinetic_particle_substrate=0.6"),
                           0.3e-6);
    EXPECT_NE(r.motion.behaviour, PushBehaviour::sliding);
    EXPECT_EQ(r.final_state.substrate.stick_to_slip, 0);
  }
}

// ------------------------------------------------------ the steppable API
TEST(PushSimulator, SteppingIsStateInStateOutAndSplitInvariant) {
  const PushModel m = model();
  PushState a = initial_push_state(m), b = initial_push_state(m);
  // One call of 0.2 s against 200 calls of 1 ms (a display's frame rate).
  step_push(m, a, 0.2, m.speed_m_per_s);
  for (int i = 0; i < 200; ++i) step_push(m, b, 1e-3, m.speed_m_per_s);
  // A slip event is not cut at a call's end (it lasts < 30 us, 3e-11 m of stage).
  EXPECT_NEAR(a.stage_m, b.stage_m, 3e-11);
  EXPECT_NEAR(b.stage_m, 0.2 * m.speed_m_per_s, 3e-11);
  EXPECT_NEAR(observe(m, a).pushed_m, observe(m, b).pushed_m, 2e-9);  // within one stick-slip tooth
  // A still stage changes nothing but the clock.
  const PushState before = b;
  step_push(m, b, 0.5, 0.0);
  EXPECT_DOUBLE_EQ(b.stage_m, before.stage_m);
  EXPECT_EQ(b.tip_m, before.tip_m);
  EXPECT_NEAR(b.time_s, before.time_s + 0.5, 1e-12);
  EXPECT_EQ(b.faults, 0);
}

TEST(PushSimulator, PlannerPredictsTheDisplacementOnTheSample) {
  const PushModel m = model(kTipHolds + ",friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07");
  const Vec2 start(1e-6, 2e-6), dir(0, 2);  // any length: it is normalised
  const PushPrediction p = predict_push(m, start, dir, 2e-6);
  EXPECT_EQ(p.behaviour, PushBehaviour::sliding);
  // The particle moves the stage travel less what the contacts took up
  // before it slid (its lab displacement, ~10 nm here).
  EXPECT_NEAR(p.displacement_m, 2e-6, 20e-9);
  EXPECT_NEAR(p.final_xy_m.x(), 1e-6, 1e-15);
  EXPECT_NEAR(p.final_xy_m.y(), 2e-6 + p.displacement_m, 1e-15);
}
