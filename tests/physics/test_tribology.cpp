// Tribology from the normal deflection (thesis Sec. 7.6, Eq. 7.19-7.21 with
// ERRATA): the corrected closed form against its inputs, the estimators
// against the friction the simulator was given, and the behaviour classifier
// on simulated traces of each behaviour with and without seeded noise.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/core/seeded_random.hpp"
#include "physics/pushing/push_run.hpp"
#include "physics/tribology/tribology.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

PushModel model(const std::string& overrides = "") {
  return make_push_model(load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-7.5.4.json",
                                     overrides.empty() ? ParamOverrides{} : parse_overrides(overrides)));
}

DeflectionTrace simulate(const PushModel& m, double distance, std::size_t rows = 3000) {
  PushRunOptions o;
  o.distance_m = distance;
  o.sample_step_m = distance / double(rows);
  const PushRun run = run_push(m, o);
  DeflectionTrace t;
  for (const auto& h : run.history) {
    t.t_s.push_back(h.time_s);
    t.zeta_z_m.push_back(h.zeta_z_m);
  }
  return t;
}

DeflectionTrace noisy(DeflectionTrace t, double sigma, std::uint64_t seed) {
  core::SeededRandom rng(seed);
  for (double& z : t.zeta_z_m) z += sigma * rng.gaussian();
  return t;
}

double rms_wiggle(const DeflectionTrace& t) {
  // RMS about the mean over the second half (the part the classifier judges).
  const std::size_t n = t.zeta_z_m.size(), h = n / 2;
  double mean = 0, var = 0;
  for (std::size_t i = h; i < n; ++i) mean += t.zeta_z_m[i];
  mean /= double(n - h);
  for (std::size_t i = h; i < n; ++i) var += (t.zeta_z_m[i] - mean) * (t.zeta_z_m[i] - mean);
  return std::sqrt(var / double(n - h));
}

// The three reference regimes (docs/pushing.md, "Behaviours").
const std::string kSliding =
    "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,friction_static_particle_substrate=0.1,"
    "friction_kinetic_particle_substrate=0.07";
const std::string kStickSlip =
    "friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,friction_static_particle_substrate=0.15,"
    "friction_kinetic_particle_substrate=0.05,friction_slip_weakening_distance_m=1e-9";
const std::string kRolling =
    "friction_static_tip_particle=0.2,friction_kinetic_tip_particle=0.2,particle_out_of_roundness=0.002";

}  // namespace

TEST(TribologyClosedForm, Eq721AndTheWorkedExampleFromTheirInputs) {
  // Sec. 7.6.3: zeta_z* = 50 nm, alpha = 15 deg, beta = 30 deg, mu_ta^s = 0.3,
  // A_as = 4 pi R_a gamma_L (no electrostatics), R_a = 1 um, kappa = 144 MN/m^2.
  const PushModel m = model("particle_substrate_contact_potential_V=0");
  const double a_as = 4 * std::numbers::pi * 1e-6 * 0.072;
  ASSERT_NEAR(m.substrate.adhesion_N, a_as, 1e-6 * a_as);
  const TribologyEstimate e = estimate_from_peak(m, 50e-9, TipFrictionRatio::thesis_static);
  const double g = 15 * deg, mu = 0.3, c3 = 3 * 6.7 / (2 * 155.0);
  const double c_zeta = 8.0 / (std::sin(g) + mu * std::cos(g) + (std::cos(g) - mu * std::sin(g)) * c3);
  EXPECT_NEAR(e.c_zeta_N_per_m, c_zeta, 1e-9 * c_zeta);  // Eq. 7.21
  const double n = c_zeta * 50e-9;                          // ERRATA: the normal force
  const double f = n * (std::cos(30 * deg) - mu * std::sin(30 * deg));
  EXPECT_NEAR(e.tip_normal_N, n, 1e-9 * n);
  EXPECT_NEAR(e.shear_force_N, f, 1e-9 * f);
  // Eq. 7.19 with the + sign of Eq. 7.11 (ERRATA).
  EXPECT_NEAR(e.mu_s, f / (a_as + n * (std::sin(30 * deg) + mu * std::cos(30 * deg))), 1e-9);
  EXPECT_NEAR(e.contact_radius_m, std::sqrt(f / (std::numbers::pi * 144e6)), 1e-15);
  // The printed 265 nN and mu = 0.05 do not follow from these inputs; only
  // a* = sqrt(f*/(pi kappa)) is consistent with the printed f* (24.2 nm).
  EXPECT_GT(std::abs(e.shear_force_N - 265e-9), 100e-9);
  EXPECT_GT(std::abs(e.mu_s - 0.05), 0.1);
  EXPECT_NEAR(std::sqrt(265e-9 / (std::numbers::pi * 144e6)), 24.2e-9, 0.05e-9);
  // With the tip friction ratio of the particle's moment balance,
  // tau(30 deg) = cos b/(1 + sin b) = 0.577, instead of mu_ta^s, the printed
  // f* = 265 nN and a* = 24.2 nm do follow (the printed mu = 0.05 still not:
  // f*/(A_as + F_ta) = 0.195).
  const TribologyEstimate t = estimate_from_peak(m, 50e-9, TipFrictionRatio::torque_balance);
  EXPECT_NEAR(t.shear_force_N, 265e-9, 2e-9);
  EXPECT_NEAR(t.contact_radius_m, 24.2e-9, 0.1e-9);
  EXPECT_NEAR(t.mu_s, 0.195, 0.002);
}

TEST(TribologyNoise, RobustSigmaOfSeededNoiseOnATrend) {
  core::SeededRandom rng(7);
  std::vector<double> z;
  for (int i = 0; i < 20000; ++i) z.push_back(1e-9 * i * 1e-3 + 2e-10 * rng.gaussian());
  // The second-difference MAD is unbiased for Gaussian noise; 3 % covers
  // its sampling spread at 20000 samples.
  EXPECT_NEAR(trace_noise_m(z), 2e-10, 0.03 * 2e-10);
}

TEST(TribologyEstimator, RecoversTheStaticFrictionAndContactRadius) {
  for (const double mu_s : {0.03, 0.05}) {
    const PushModel m = model("friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,"
                              "friction_static_particle_substrate=" +
                              std::to_string(mu_s) +
                              ",friction_kinetic_particle_substrate=" + std::to_string(0.7 * mu_s));
    PushRunOptions o;
    o.distance_m = 0.6e-6;
    o.sample_step_m = 0.25e-9;
    const PushRun run = run_push(m, o);
    ASSERT_EQ(run.final_state.shear, ShearKind::substrate);
    DeflectionTrace t;
    for (const auto& h : run.history) t.t_s.push_back(h.time_s), t.zeta_z_m.push_back(h.zeta_z_m);
    // The truth: the substrate's friction when it gave way.
    const double f_true = run.final_state.shear_forces.substrate_friction_N;
    const double a_true = std::sqrt(f_true / (std::numbers::pi * m.shear_strength_Pa));
    for (const double noise_fraction : {0.0, 0.01}) {
      const double sigma = noise_fraction * std::abs(run.final_state.shear_zeta_z_m);
      const TribologyResult r = analyse_trace(m, noisy(t, sigma, 11), TipFrictionRatio::torque_balance);
      ASSERT_TRUE(r.has_peak) << mu_s;
      ASSERT_TRUE(r.model_estimate.valid) << mu_s;
      // Loading-curve inversion: 2 % clean (the peak sampled at 0.25 nm of
      // stage travel), 10 % with 1 % noise (smoothing the noise rounds the
      // peak off: the estimate reads low).
      const double tol = noise_fraction > 0 ? 0.10 : 0.02;
      EXPECT_NEAR(r.model_estimate.mu_s, mu_s, tol * mu_s) << "noise " << noise_fraction;
      EXPECT_NEAR(r.model_estimate.shear_force_N, f_true, tol * f_true) << "noise " << noise_fraction;
      EXPECT_NEAR(r.model_estimate.contact_radius_m, a_true, tol * a_true) << "noise " << noise_fraction;
      // The closed form (torque balance, no rolling moment) reads low: the
      // rolling contact carries part of the moment (15-20 % here).
      EXPECT_LT(r.estimate.mu_s, mu_s);
      EXPECT_GT(r.estimate.mu_s, 0.7 * mu_s);
    }
  }
}

TEST(TribologyClassifier, SimulatedBehavioursWithAndWithoutNoise) {
  struct Case {
    const char* name;
    std::string overrides;
    double distance;
    const char* expect;
  };
  const Case cases[] = {{"sliding", kSliding, 2e-6, "sliding"},
                        {"stick-slip", kStickSlip, 1.5e-6, "stick-slip"},
                        {"rolling", kRolling, 11e-6, "rolling"}};
  int right = 0, total = 0;
  for (const Case& c : cases) {
    const PushModel m = model(c.overrides);
    const DeflectionTrace clean = simulate(m, c.distance);
    EXPECT_STREQ(analyse_trace(m, clean).classification.behaviour, c.expect) << c.name;
    // Noise at 20 % of the trace's late wiggle (for the flat sliding trace,
    // 1 % of its level), 10 seeds.
    const double level = std::abs(clean.zeta_z_m.back());
    const double sigma = std::string(c.expect) == "sliding" ? 0.01 * level : 0.2 * rms_wiggle(clean);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const TribologyResult r = analyse_trace(m, noisy(clean, sigma, seed));
      ++total;
      if (std::string(r.classification.behaviour) == c.expect) ++right;
      else ADD_FAILURE() << c.name << " seed " << seed << " -> " << r.classification.behaviour << " ("
                         << r.classification.reason << ")";
    }
  }
  // Stated accuracy with noise: all 30 (the test reports each miss).
  EXPECT_EQ(right, total);
}
