// The Nano Simulator's z axis (stage + cantilever + electronics) as the
// real-time loop drives it: contact, the force the electronics report, the
// ±10 V saturation, and both cantilever stepping modes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "physics/probe/probe_simulator.hpp"
#include "tests/common/preset_params.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {
Params preset(const std::string& name, const std::string& overrides = "") {
  return test_util::preset_params(name, overrides);
}
}  // namespace

TEST(ProbeSimulator, PressingIntoTheSampleGivesTheSeriesSpringForce) {
  // Sec. 6.7.1's touch: the tip 0.6 µm above Si. Drive the stage 20 nm past
  // the surface and hold: the force settles at k_series × overtravel minus
  // the adhesion, and the electronics report it (S = 0.033 µm/V).
  const Params p = preset("thesis-6.7.1", "deflection_noise_pp_V=0");
  for (const CantileverStepping stepping : {CantileverStepping::quasi_static, CantileverStepping::dynamic}) {
    ProbeSimulatorOptions o;
    o.stepping = stepping;
    ProbeSimulator probe(p, o);
    EXPECT_FALSE(probe.truth().in_contact);
    EXPECT_NEAR(probe.truth().force_N, 0.0, 1e-11);  // 0.6 µm away: beyond every force
    for (int i = 0; i < 1500; ++i) probe.step(1e-3, std::min(1.0, i / 1000.0) * 0.62e-6);
    const ProbeTruth& t = probe.truth();
    EXPECT_TRUE(t.in_contact);
    // The stage holds 0.62 µm to within its noise; the base is 20 nm past
    // the undeflected contact, and the tip is pushed back by ζ.
    EXPECT_NEAR(t.stage_position_m, 0.62e-6, 20e-9);
    EXPECT_NEAR(t.base_gap_m, 0.6e-6 - t.stage_position_m, 1e-15);
    EXPECT_GT(t.force_N, 50e-9);
    EXPECT_NEAR(t.force_N, p.cantilever.stiffness_N_per_m * (t.gap_m - t.base_gap_m), 1e-18);
    // The electronics read the force back through S (no noise here).
    EXPECT_NEAR(probe.reading().force_from_reading_N, t.force_N, 1e-6 * t.force_N);
    EXPECT_FALSE(probe.reading().deflection_saturated);
    // The stage sensor reads in 10 nm steps.
    EXPECT_NEAR(std::remainder(probe.reading().stage_measured_m, 10e-9), 0.0, 1e-15);
  }
}

TEST(ProbeSimulator, DeflectionSaturatesAtTenVolts) {
  // ζ = 10 V × 0.033 µm/V = 0.33 µm of deflection saturates the amplifier
  // (Sec. 7.5.4 stops a push there): push the base 0.5 µm into the sample.
  const Params p = preset("thesis-6.7.1");
  ProbeSimulator probe(p);
  for (int i = 0; i < 1500; ++i) probe.step(1e-3, std::min(1.0, i / 1000.0) * 1.1e-6);
  EXPECT_TRUE(probe.reading().deflection_saturated);
  EXPECT_EQ(probe.reading().deflection_V, 10.0);
  EXPECT_GT(probe.truth().deflection_m, 0.33e-6);
}

TEST(ProbeSimulator, RetractingPullsOffWithHysteresis) {
  // Approach into contact, then retract: the tip stays in contact past the
  // point where it came in (adhesion) and lets go with a jump.
  const Params p = preset("thesis-table-6.2", "deflection_noise_pp_V=0,stage_noise_pp_m=0");
  ProbeSimulatorOptions o;
  o.initial_gap_m = 100e-9;
  ProbeSimulator probe(p, o);
  double contact_in = -1, contact_out = -1;
  for (int i = 0; i < 2000; ++i) {
    const double ref = i < 1000 ? 110e-9 * i / 1000.0 : 110e-9 * (2000 - i) / 1000.0;
    const bool before = probe.truth().in_contact;
    probe.step(1e-3, ref);
    if (!before && probe.truth().in_contact && contact_in < 0) contact_in = probe.truth().stage_position_m;
    if (before && !probe.truth().in_contact && i >= 1000) contact_out = probe.truth().stage_position_m;
  }
  ASSERT_GT(contact_in, 0);
  ASSERT_GT(contact_out, 0);
  EXPECT_LT(contact_out, contact_in);  // held on longer while retracting
  EXPECT_GE(probe.truth().jumps, 2);
  EXPECT_FALSE(probe.truth().in_contact);
}
