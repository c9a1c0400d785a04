// The calibrations (haptics/calibration) on the in-process Nano Simulator
// and on the simulated DAQ rig, with values hidden from them: the spring
// constant by the thermal method within 5 %, the deflection sensitivity
// within 2 %, the stage's settling against Fig. 3.17.
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/calibration/calibrations.hpp"
#include "haptics/calibration/thermal_spectrum.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/thermal_mode.hpp"

namespace telenano::calibration {
namespace {

const std::string kRig = std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/thesis-daq-sim.json";

physics::Params params(const std::string& set = "") {
  physics::ParamOverrides o;
  if (!set.empty()) o = physics::parse_overrides(set);
  return physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-6.7.1.json", o);
}
haptics::RigConfig rig() { return haptics::rig_from_json(json::parse_file(kRig), kRig); }

haptics::NanoSimulatorSlave sim_slave(const physics::Params& p) {
  haptics::NanoSimulatorOptions o;
  o.initial_gap_m = 1e-6;
  o.thermal_noise = true;
  return haptics::NanoSimulatorSlave(p, o);
}

TEST(ThermalSpectrum, TheFitRecoversAKnownModesVariance) {
  // A mode at 20 kHz, Q = 30, sampled at 200 kHz with white noise on top.
  physics::ThermalMode mode({0.2, 20e3, 30}, 300, 9);
  core::SeededRandom noise(4);
  std::vector<double> x(1 << 19);
  for (double& v : x) v = mode.step(5e-6) + 2e-11 * noise.gaussian();
  const Spectrum s = welch_psd(x, 5e-6, 2048);
  const ResonanceFit f = fit_resonance(s);
  EXPECT_NEAR(f.f0_Hz, 20e3, 100);
  EXPECT_NEAR(f.quality_factor, 30, 3);
  // 511 averaged segments: the area to about 1.5 %; 5 % is three sigma.
  EXPECT_NEAR(f.mode_variance / mode.variance_m2(), 1.0, 0.05);
  EXPECT_GT(f.mode_variance_sigma, 0);
  EXPECT_LT(f.mode_variance_sigma / f.mode_variance, 0.05);
  // The floor: 2 sigma^2 dt for white noise (one-sided).
  EXPECT_NEAR(f.floor / (2 * 4e-22 * 5e-6), 1.0, 0.15);
}

TEST(ThermalSpectrum, WhiteNoiseAloneHasNoResonance) {
  core::SeededRandom noise(2);
  std::vector<double> x(1 << 16);
  for (double& v : x) v = noise.gaussian();
  EXPECT_THROW(fit_resonance(welch_psd(x, 1e-6, 1024)), InputError);
}

TEST(Calibrations, SpringConstantRecoversAHiddenKc) {
  // The simulator's k_c is 2 N/m; the calibration knows only S and T.
  const physics::Params truth = params("cantilever_stiffness_N_per_m=2");
  haptics::NanoSimulatorSlave slave = sim_slave(truth);
  haptics::ProcedureClock clock(slave);
  haptics::RigConfig r = rig();
  r.k_c_N_per_m = 8;  // the nominal value it does not use
  SpringOptions o;
  o.temperature_K = truth.environment.temperature_K;
  o.expected_resonance_Hz = truth.cantilever.resonance_Hz;
  const SpringCalibration c = calibrate_spring_constant(slave, clock, r, o);
  EXPECT_NEAR(c.k_c_N_per_m / 2.0, 1.0, 0.05) << c.k_c_N_per_m;
  EXPECT_NEAR(c.fit.f0_Hz, truth.cantilever.resonance_Hz, 0.01 * truth.cantilever.resonance_Hz);
  EXPECT_GT(c.k_c_uncertainty_N_per_m, 0);
  EXPECT_LT(c.k_c_uncertainty_N_per_m, 0.05 * c.k_c_N_per_m);
}

TEST(Calibrations, SpringConstantRefusesWhenThePeakWouldAlias) {
  haptics::NanoSimulatorSlave slave = sim_slave(params());
  haptics::ProcedureClock clock(slave);
  SpringOptions o;
  o.rate_hz = 100e3;  // the thesis board: 10 us per conversion
  o.expected_resonance_Hz = 150e3;
  EXPECT_THROW(calibrate_spring_constant(slave, clock, rig(), o), InputError);
}

TEST(Calibrations, DeflectionRecoversAHiddenSensitivity) {
  const physics::Params truth = params("deflection_sensitivity_m_per_V=0.05e-6");
  haptics::NanoSimulatorSlave slave = sim_slave(truth);
  haptics::ProcedureClock clock(slave);
  const DeflectionCalibration c = calibrate_deflection(slave, clock, rig());
  // Within 2 %: the contact's own stiffness takes about 1 % (the slope in
  // contact is k_contact / (k_c + k_contact) of one), the fit less.
  EXPECT_NEAR(c.S_m_per_V / 0.05e-6, 1.0, 0.02) << c.S_m_per_V;
  EXPECT_GT(c.S_uncertainty_m_per_V, 0);
  EXPECT_GT(c.points_used, 100u);
}

TEST(Calibrations, DeflectionOnTheSimulatedDaqRigFindsSAndNullsVoff) {
  // The cantilever's bridge is off by 0.4 mV (40 mV after G1, 4 V after G2):
  // the calibration's V_off brings the free reading back to zero.
  const physics::Params truth = params("deflection_sensitivity_m_per_V=0.04e-6");
  haptics::SimulatedDaqOptions o;
  o.world.initial_gap_m = 1e-6;
  o.bridge_imbalance_V = 0.4e-3;
  haptics::RigConfig r = rig();
  haptics::DaqRigSlave slave(r, std::make_unique<haptics::SimulatedDaq>(truth, o));
  haptics::ProcedureClock clock(slave);
  const DeflectionCalibration c = calibrate_deflection(slave, clock, r);
  EXPECT_NEAR(c.free_V, 4.0, 0.05);
  EXPECT_NEAR(c.V_off_V, -0.04, 0.0006);  // -V_free / G2, to the noise
  EXPECT_NEAR(c.S_m_per_V / 0.04e-6, 1.0, 0.02) << c.S_m_per_V;
  // Applied: with the new V_off on D/A 3 the free cantilever reads about 0 V.
  r.bridge.offset_V = c.V_off_V;
  haptics::DaqRigSlave calibrated(r, std::make_unique<haptics::SimulatedDaq>(truth, o));
  EXPECT_NEAR(calibrated.read().deflection_V, 0.0, 0.06);
}

TEST(Calibrations, StageStepsSettleAsFig317) {
  haptics::NanoSimulatorSlave slave = sim_slave(params());
  haptics::ProcedureClock clock(slave, 2e-4);
  const StageCalibration c = calibrate_stage(slave, clock, rig());
  // The simulated stage settles 0.5 um in 25 ms (xy) and 21 ms (z) by its
  // true position (telenano stage-step); from the averaged LVDT readings,
  // within 3 ms of that.
  EXPECT_NEAR(c.axes[0].settling_time_s, 25.5e-3, 3e-3);
  EXPECT_NEAR(c.axes[1].settling_time_s, 25.5e-3, 3e-3);
  EXPECT_NEAR(c.axes[2].settling_time_s, 20.9e-3, 3e-3);
  for (const auto& a : c.axes) {
    EXPECT_LT(a.overshoot, 0.03);  // the PI + notch loop is well damped
    EXPECT_NEAR(a.final_error_m, 0.0, 10e-9);
  }
}

TEST(Calibrations, SettleOfAFirstOrderStep) {
  // x = 1 - exp(-t/tau): 2 % at tau ln 50.
  std::vector<double> t, x;
  for (int i = 1; i <= 2000; ++i) t.push_back(i * 1e-4), x.push_back(1.0 - std::exp(-t.back() / 0.005));
  const AxisStep a = settle(t, x, 1.0, 0.02);
  EXPECT_NEAR(a.settling_time_s, 0.005 * std::log(50.0), 1e-4);
  EXPECT_NEAR(a.overshoot, 0.0, 1e-9);
}

}  // namespace
}  // namespace telenano::calibration
