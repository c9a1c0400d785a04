// Scaling (Sec. 5.1, 5.2): the worked numbers of Sec. 5.1.1 recomputed from
// their inputs (delta_max = 0.3 um, H = 0.1 um, k_c = 8 N/m, S = 0.033 um/V,
// 50 mV peak-to-peak noise, +-10 V electronics; master 2 cm / 0.004 cm,
// +-18 N / 0.1 N).
#include <gtest/gtest.h>

#include "haptics/control/scaling.hpp"
#include "physics/params/params.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

TEST(Scaling, Section511Resolutions) {
  const ScalingReport r = compute_scaling(SlaveLimits{}, MasterLimits{}, 10e-9);
  EXPECT_NEAR(r.delta_max_limit_m, 0.33e-6, 1e-15);  // 10 S
  EXPECT_NEAR(r.force_noise_N, 13.2e-9, 1e-15);      // "13 nN" = 0.05 k_c S
  EXPECT_NEAR(r.f_s_limit_N, 2.64e-6, 1e-15);        // "2.6 uN" = 10 k_c S
  EXPECT_NEAR(r.force_step_N, 80e-9, 1e-15);         // k_c delta_p
  // Closed loop: noise + position step = 93.2 nN (the thesis rounds to "90 nN").
  EXPECT_NEAR(r.delta_f_N, 93.2e-9, 1e-15);
}

TEST(Scaling, Section511StepCounts) {
  SlaveLimits s;
  ScalingReport r = compute_scaling(s, MasterLimits{}, 0);
  EXPECT_NEAR(r.N_p, 40, 1e-9);
  // 20 k_c S / delta_f = 5.28 uN / 93.2 nN = 56.65; the thesis' "58" is 5.28/0.09.
  EXPECT_NEAR(r.N_f, 5.28e-6 / 93.2e-9, 1e-9);
  EXPECT_NEAR(r.N_f, 56.65, 0.01);
  s.delta_p_m = 1e-9;
  r = compute_scaling(s, MasterLimits{}, 0);
  EXPECT_NEAR(r.N_p, 400, 1e-9);
  EXPECT_NEAR(r.N_f, 5.28e-6 / 21.2e-9, 1e-9);  // closed loop at 1 nm: 249, not 400
  // ERRATA: "N_f = 400 for delta_p = 1 nm" is the open-loop figure (noise only).
  s.closed_loop = false;
  r = compute_scaling(s, MasterLimits{}, 0);
  EXPECT_NEAR(r.N_f, 400, 1e-9);
  // The master: N_p = 2 cm / 0.004 cm = 500, N_f = 36 N / 0.1 N = 360.
  EXPECT_NEAR(r.master_N_p, 500, 1e-9);
  EXPECT_NEAR(r.master_N_f, 360, 1e-9);
}

// Eq. 5.5: alpha_p = (H + delta_max) / 2 cm, alpha_f = (f_m^max - f_m^min) / 3.2 uN;
// Goldfarb: alpha_f = 1/L and 1/L^2 with L = alpha_p.
TEST(Scaling, FactorRules) {
  const ScalingReport r = compute_scaling(SlaveLimits{}, MasterLimits{}, 0);
  EXPECT_NEAR(r.L, 2e-5, 1e-18);
  EXPECT_NEAR(r.heuristic.alpha_p, 2e-5, 1e-18);
  EXPECT_NEAR(r.heuristic.alpha_f, 36.0 / 3.2e-6, 1e-3);
  EXPECT_NEAR(r.heuristic.master_force_span_N, 36.0, 1e-9);  // the heuristic uses the whole device range
  EXPECT_NEAR(r.structural.alpha_f, 5e4, 1e-6);
  EXPECT_NEAR(r.surface.alpha_f, 2.5e9, 1e-3);
  EXPECT_NEAR(r.structural.master_force_span_N, 5e4 * 3.2e-6, 1e-12);
}

TEST(Scaling, ScanSpeedLimit) {
  MasterLimits m;
  EXPECT_NEAR(compute_scaling(SlaveLimits{}, m, 10e-9).speed_limit_m_per_s, 10e-9 * 1.3178, 1e-15);
  m.bandwidth_Hz = 30;  // the table's figure: 300 nm/s for 10 nm features
  EXPECT_NEAR(compute_scaling(SlaveLimits{}, m, 10e-9).speed_limit_m_per_s, 300e-9, 1e-15);
}

TEST(Scaling, LinearAndImpedance) {
  const LinearScaling lin{4e-3, 2e6};
  EXPECT_DOUBLE_EQ(lin.slave_position_for(1e-4), 4e-7);
  EXPECT_DOUBLE_EQ(lin.master_force_for(1e-6), 2.0);
  // Eq. 5.2 term by term.
  const ImpedanceScaling imp{10.0, 1e-11, 1e-6, 8.0};
  EXPECT_NEAR(imp.scaled_force_N(0, 0, 1), 1e4 * 1e-11, 1e-20);
  EXPECT_NEAR(imp.scaled_force_N(0, 1, 0), 100 * 1e-6, 1e-18);
  EXPECT_NEAR(imp.scaled_force_N(1, 0, 0), 800, 1e-9);
}

TEST(Scaling, RejectsImpossibleLimits) {
  SlaveLimits s;
  s.delta_p_m = 0;
  EXPECT_THROW(compute_scaling(s, MasterLimits{}, 0), InputError);
  s = SlaveLimits{};
  s.f_s_min_N = s.f_s_max_N;
  EXPECT_THROW(compute_scaling(s, MasterLimits{}, 0), InputError);
  MasterLimits m;
  m.range_m = -1;
  EXPECT_THROW(compute_scaling(SlaveLimits{}, m, 0), InputError);
}

// The slave's limits from a parameter set (the CLI's `scaling --preset` and
// the app's training sessions both read them here): Sec. 5.1.1's rig gives
// the section's own numbers, the force span scales with the cantilever.
TEST(Scaling, SlaveLimitsFromAParameterSet) {
  physics::Params p;
  p.cantilever.stiffness_N_per_m = 8;
  p.electronics.sensitivity_m_per_V = 0.033e-6;
  p.electronics.saturation_V = 10;
  p.electronics.noise_pp_V = 0.05;
  p.stage.control = physics::StageControl::closed_loop;
  p.stage.sensor_resolution_m = 10e-9;
  p.stage.open_loop_resolution_m = 1e-9;
  SlaveLimits s = slave_limits(p);
  const SlaveLimits thesis;
  EXPECT_EQ(s.k_c_N_per_m, thesis.k_c_N_per_m);
  EXPECT_EQ(s.delta_p_m, thesis.delta_p_m);
  EXPECT_TRUE(s.closed_loop);
  // 10 V k_c S = 2.64 uN, and -0.6/2.6 of it (the thesis rounds to 2.6 and -0.6 uN).
  EXPECT_NEAR(s.f_s_max_N, 2.64e-6, 1e-18);
  EXPECT_NEAR(s.f_s_min_N, -2.64e-6 * 0.6 / 2.6, 1e-18);
  EXPECT_NEAR(s.f_s_min_N / s.f_s_max_N, -0.6 / 2.6, 1e-15);
  EXPECT_EQ(s.delta_max_m, thesis.delta_max_m);  // 0.3 um is under 10 S = 0.33 um
  EXPECT_EQ(s.H_m, thesis.H_m);
  // A softer cantilever: the span shrinks with k_c, the indentation cap with S.
  p.cantilever.stiffness_N_per_m = 0.2;
  p.electronics.sensitivity_m_per_V = 0.01e-6;
  s = slave_limits(p);
  EXPECT_NEAR(s.f_s_max_N, 10 * 0.2 * 0.01e-6, 1e-21);
  EXPECT_NEAR(s.delta_max_m, 10 * 0.01e-6, 1e-21);
  // Open loop: the open-loop resolution; a zero resolution is floored at 1 pm.
  p.stage.control = physics::StageControl::open_loop;
  EXPECT_EQ(slave_limits(p).delta_p_m, 1e-9);
  EXPECT_FALSE(slave_limits(p).closed_loop);
  p.stage.open_loop_resolution_m = 0;
  EXPECT_EQ(slave_limits(p).delta_p_m, 1e-12);
}
