// The thesis' teleoperation scenarios, on the simulated clock: their
// steady-state ratios against the closed forms, and determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/session/scenarios.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
ScenarioRun run(const std::string& name, ControllerKind controller, const std::string& op = "") {
  const ScenarioSetup setup = scenario_setup(name);
  physics::ParamOverrides overrides;
  if (!setup.preset_overrides.empty()) overrides = physics::parse_overrides(setup.preset_overrides);
  const physics::Params params =
      physics::load_params(std::string(TELENANO_SOURCE_DIR "/assets/params/") + setup.preset + ".json", overrides);
  const std::string spec = op.empty() ? setup.default_operator : op;
  ScriptedOperator hand(parse_builtin_profile(spec.substr(spec.find(':') + 1), {}));
  ScenarioRunOptions o;
  o.controller = controller;
  o.duration_s = setup.duration_s;
  o.hand = &hand;
  return run_scenario(setup, params, o);
}
}  // namespace

// Sec. 6.7.1 with FRS: the physical master rests where F_m = alpha_f F_s
// (ratio 1); the slave keeps 5.16's K_p/(1 + K_p) = 10/11 of alpha_p x_m.
// Tolerances: 1 % (deflection noise averaged over the steady window).
TEST(Scenarios, TouchSiFrsRatios) {
  const ScenarioRun r = run("touch-si", ControllerKind::ForceReflectingServo);
  ASSERT_TRUE(std::isfinite(r.summary.contact_time_s));
  EXPECT_GT(r.summary.contact_time_s, 0.5);
  EXPECT_NEAR(r.summary.steady_force_ratio, 1.0, 0.01);
  EXPECT_NEAR(r.summary.steady_position_ratio, 10.0 / 11.0, 0.01);
  EXPECT_NEAR(r.summary.max_F_m_N, 2.0, 1e-9);
  for (auto n : r.summary.fault_ticks) EXPECT_EQ(n, 0u);
  EXPECT_EQ(r.records.size(), 3500u);
}

// Fig. 6.18 with VI (K_v = 0, K_f = 20): ERRATA's 5.14 gives
// F_m/F_s = alpha_f (1 + 1/K_f), i.e. a ratio of 1.05; 5.13 gives 1.
TEST(Scenarios, TouchMicaViRatios) {
  const ScenarioRun r = run("touch-mica", ControllerKind::VirtualImpedance);
  ASSERT_TRUE(std::isfinite(r.summary.contact_time_s));
  EXPECT_GT(r.summary.contact_time_s, 0.8);  // the operator starts at 0.8 s
  EXPECT_NEAR(r.summary.steady_force_ratio, 1.05, 0.01);
  EXPECT_NEAR(r.summary.steady_position_ratio, 1.0, 0.03);
  for (auto n : r.summary.fault_ticks) EXPECT_EQ(n, 0u);
}

// Tactile: the raised lines are felt as force steps of alpha_f k_c (20 nm) = 0.16 N.
TEST(Scenarios, TactileGratingIsFeltAsForceSteps) {
  const ScenarioRun r = run("tactile-grating", ControllerKind::ForceReflectingServo);
  double high = 0, low = 0;
  int n_high = 0, n_low = 0;
  for (const auto& rec : r.records) {
    if (rec.t_s < 0.5) continue;
    (rec.surface_height_m > 10e-9 ? high : low) += rec.alpha_f_slave_F_N;
    ++(rec.surface_height_m > 10e-9 ? n_high : n_low);
  }
  ASSERT_GT(n_high, 100);
  ASSERT_GT(n_low, 100);
  EXPECT_NEAR(high / n_high - low / n_low, 1e6 * 8.0 * 20e-9, 0.15 * 0.16);
}

TEST(Scenarios, SimulatedRunsAreDeterministic) {
  const ScenarioRun a = run("touch-mica", ControllerKind::VirtualImpedance);
  const ScenarioRun b = run("touch-mica", ControllerKind::VirtualImpedance);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < a.records.size(); i += 97) {
    EXPECT_EQ(a.records[i].master_x_m, b.records[i].master_x_m);
    EXPECT_EQ(a.records[i].slave_F_N, b.records[i].slave_F_N);
  }
  EXPECT_EQ(a.scheduling, "simulated clock");
}

TEST(Scenarios, SummaryOfSyntheticRecords) {
  std::vector<TeleopRecord> rec(1000);
  for (std::size_t i = 0; i < rec.size(); ++i) {
    TeleopRecord& r = rec[i];
    r = {};
    r.t_s = i * 1e-3;
    r.contact = i >= 200;
    r.master_x_m = i >= 200 ? 1e-3 : i * 5e-6;
    r.master_F_N = i >= 200 ? 2.0 : 0.0;
    r.slave_x_m = 0.5 * 2e-3 * r.master_x_m;  // alpha_p = 2e-3, half of it
    r.slave_F_N = i >= 200 ? 1e-6 : 0.0;  // alpha_f = 1e6: F_m / (alpha_f F_s) = 2
  }
  const ScenarioSummary s = summarize(rec, {2e-3, 1e6});
  EXPECT_NEAR(s.contact_time_s, 0.2, 1e-12);
  EXPECT_NEAR(s.steady_force_ratio, 2.0, 1e-12);
  EXPECT_NEAR(s.steady_position_ratio, 0.5, 1e-12);
  EXPECT_NEAR(s.rms_force_error_N, 1.0, 1e-12);
  EXPECT_NEAR(s.rms_position_error_m, 1e-6, 1e-15);
  EXPECT_NEAR(s.max_F_m_N, 2.0, 1e-12);
  std::vector<TeleopRecord> free(rec.begin(), rec.begin() + 150);
  EXPECT_TRUE(std::isnan(summarize(free, {2e-3, 1e6}).contact_time_s));
}

TEST(Scenarios, UnknownNameIsAnInputError) { EXPECT_THROW(scenario_setup("touch-gold"), InputError); }
