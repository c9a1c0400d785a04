// The Nano Simulator slave: the physics pieces behind SlaveDevice.
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
physics::Params si() {
  // Sec. 6.7.1's Si tip on Si, noise off and a continuous stage sensor for
  // exact checks (with 10 nm LVDT steps the closed loop dithers by nm).
  return physics::load_params(
      TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json",
      physics::parse_overrides("deflection_noise_pp_V=0,stage_noise_pp_m=0,stage_sensor_resolution_m=0"));
}
void run(NanoSimulatorSlave& slave, double z_m, double seconds) {
  for (int i = 0; i < int(seconds * 1000); ++i) {
    slave.command_z(z_m);
    slave.advance(i * 1e-3, 1e-3);
  }
}
}  // namespace

TEST(NanoSimulator, FreeTipReadsNoForce) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 200e-9;
  NanoSimulatorSlave slave(si(), o);
  const SlaveSample s = slave.read();
  EXPECT_NEAR(s.force_N, 0.0, 1e-12);  // beyond the 100 nm cut-off of the surface forces
  EXPECT_FALSE(slave.truth().contact);
  EXPECT_NEAR(s.z_m, slave.specs().z_max_m / 2, 10e-9);  // mid-travel, within one LVDT step
  EXPECT_DOUBLE_EQ(slave.specs().k_c_N_per_m, 8.0);
  EXPECT_EQ(slave.specs().force_resolution_N, 0.0);  // noise off here
}

// The deflection noise: uniform within the peak-to-peak (50 mV pp, k_c S =
// 0.264 uN/V: sigma = 13.2 nN / sqrt(12) = 3.8 nN); 2000 samples give it to ~5 %.
TEST(NanoSimulator, DeflectionNoise) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 200e-9;
  NanoSimulatorSlave slave(physics::load_params(TELENANO_SOURCE_DIR "/assets/params/thesis-6.7.1.json"), o);
  EXPECT_NEAR(slave.specs().force_resolution_N, 0.05 * 8 * 0.033e-6, 1e-15);
  double sum = 0, sum2 = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    slave.advance(i * 1e-3, 1e-3);
    sum += slave.read().force_N, sum2 += slave.read().force_N * slave.read().force_N;
  }
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sigma, 0.05 / std::sqrt(12.0) * 8 * 0.033e-6, 0.08 * 3.8e-9);
  EXPECT_NEAR(sum / n, 0.0, 0.5e-9);
}

// Pressing 200 nm past the surface on hard Si: the cantilever takes nearly
// all of it, F = k_c zeta with zeta ~ 200 nm (the indentation and the
// adhesion change it by a few nN; 3 % tolerance).
TEST(NanoSimulator, PressingGivesCantileverForce) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 20e-9;
  NanoSimulatorSlave slave(si(), o);
  const double z0 = slave.stage_position_m();
  run(slave, z0 + 220e-9, 0.2);
  const SlaveSample s = slave.read();
  EXPECT_TRUE(slave.truth().contact);
  EXPECT_NEAR(s.force_N, 8.0 * 200e-9, 0.03 * 1.6e-6);
  EXPECT_NEAR(s.force_N, slave.truth().force_N, 1e-12);  // noise off: the reading is the force
  EXPECT_NEAR(s.deflection_V, slave.truth().deflection_m / 0.033e-6, 1e-9);
  EXPECT_FALSE(s.deflection_saturated);
}

TEST(NanoSimulator, DeflectionSaturatesAtTenVolts) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 20e-9;
  NanoSimulatorSlave slave(si(), o);
  run(slave, slave.stage_position_m() + 600e-9, 0.2);
  const SlaveSample s = slave.read();
  EXPECT_TRUE(s.deflection_saturated);
  EXPECT_DOUBLE_EQ(s.deflection_V, 10.0);
  EXPECT_NEAR(s.force_N, 10 * 8 * 0.033e-6, 1e-15);
  EXPECT_GT(slave.truth().force_N, s.force_N);
}

TEST(NanoSimulator, PreloadApproachesBeforeStart) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 1e-9;
  o.preload_N = 0.5e-6;
  NanoSimulatorSlave slave(si(), o);
  EXPECT_TRUE(slave.truth().contact);
  EXPECT_NEAR(slave.truth().force_N, 0.5e-6, 1e-12);
  o.preload_N = 1e-3;  // beyond 10 V k_c S
  EXPECT_THROW(NanoSimulatorSlave(si(), o), InputError);
}

// Over a 20 nm step the base gap shrinks by 20 nm: the force grows by k_c times that.
TEST(NanoSimulator, TactileSurfaceUnderTheTip) {
  core::HeightMap step(64, 4, 2e-6, 0.1e-6);
  for (int c = 0; c < 64; ++c)
    for (int r = 0; r < 4; ++r) step.at(c, r) = c >= 32 ? 20e-9 : 0.0;
  NanoSimulatorOptions o;
  o.initial_gap_m = 1e-9;
  o.preload_N = 0.4e-6;
  o.surface = &step;
  o.x0_m = 0.2e-6, o.y0_m = 0.05e-6;
  NanoSimulatorSlave slave(si(), o);
  const double z = slave.stage_position_m();
  run(slave, z, 0.05);
  const double before = slave.truth().force_N;
  slave.set_xy(1.8e-6, 0.05e-6);
  run(slave, z, 0.05);  // the lateral stage settles in 25 ms
  EXPECT_NEAR(slave.truth().surface_height_m, 20e-9, 1e-15);
  EXPECT_NEAR(slave.truth().force_N - before, 8.0 * 20e-9, 0.02 * 160e-9);
}

TEST(NanoSimulator, RejectsAStartInContact) {
  NanoSimulatorOptions o;
  o.initial_gap_m = 0;
  EXPECT_THROW(NanoSimulatorSlave(si(), o), InputError);
}
