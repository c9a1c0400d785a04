// The calibrations a user runs on a new cantilever (docs/rig.md), against
// any slave, off the loop (haptics/slaves/procedures.hpp paces them: the
// simulated slaves as fast as they go, hardware in real time):
//  - deflection: the sensitivity S and the offset V_off of Eq. 3.2 from an
//    approach-retract on a hard surface (thesis Fig. 3.5): in hard contact
//    the deflection follows the stage one to one, so the contact slope dz/dV
//    is S (physics::calibrate_scale fits z on V, the LVDT's noise in the
//    dependent variable where it biases nothing); V_off is what brings the free
//    cantilever's reading to zero, V_off - V_free / G2;
//  - spring-constant: k_c by the thermal-noise method (Hutter & Bechhoefer
//    1993): the free cantilever's deflection recorded fast, the first
//    resonance of its spectrum fitted (thermal_spectrum.hpp), and
//    k_c = β k_B T / ⟨ζ₁²⟩ with ⟨ζ₁²⟩ = S² ⟨V₁²⟩ and β = 0.971 the first
//    mode's share of a rectangular beam's end deflection (Butt & Jaschke
//    1995, deflection sensed);
//  - stage: a step on each axis (x and y together, as in Fig. 3.17; z away
//    from the sample and back), repeated and averaged; the 2 % settling time
//    and the overshoot from the sensors, against the thesis' 25 ms (xy) and
//    20 ms (z).
// Each result carries its value, its uncertainty and the data it came from.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "haptics/calibration/thermal_spectrum.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::calibration {

struct DeflectionOptions {
  double target_V = 7.0;           // press until the reading has risen this much (below the 10 V limit)
  double speed_m_per_s = 0.2e-6;   // ramp speed of the approach-retract
  double start_gap_m = 50e-9;      // the ramp starts this far above the contact
};

struct DeflectionCalibration {
  double S_m_per_V = 0, S_uncertainty_m_per_V = 0;
  double V_off_V = 0;              // the new V_off of Eq. 3.2
  double free_V = 0;               // the free cantilever's reading with the old V_off
  double slope_V_per_m = 0, rms_residual_m = 0;  // the fit of z on V and its rms residual
  std::size_t points_used = 0;
  std::vector<double> z_m, deflection_V;   // the approach-retract, in order
  haptics::ApproachResult approach;
};

DeflectionCalibration calibrate_deflection(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock,
                                           const haptics::RigConfig& rig, const DeflectionOptions& options = {});

struct SpringOptions {
  double temperature_K = 295;      // T of the cantilever (the parameter set's)
  double rate_hz = 1e6;            // sampling rate of the burst (the slave's hardware)
  std::size_t samples = 1 << 20;
  double retract_m = 2e-6;         // away from the surface first
  double expected_resonance_Hz = 0;  // > 0: refuse when it is not below 0.8 Nyquist (aliasing)
  double S_relative_uncertainty = 0; // of the S used (adds 2x to k's)
};

struct SpringCalibration {
  double k_c_N_per_m = 0, k_c_uncertainty_N_per_m = 0;
  double S_m_per_V = 0, temperature_K = 0, rate_hz = 0;
  std::size_t samples = 0;
  ResonanceFit fit;                // in V²
  Spectrum spectrum;               // V²/Hz
};

SpringCalibration calibrate_spring_constant(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock,
                                            const haptics::RigConfig& rig, const SpringOptions& options = {});

struct StageOptions {
  double step_m = 0.5e-6;          // Fig. 3.17's (0,0) -> (0.5 um, 0.5 um)
  double record_s = 0.08;          // after each step
  int repeats = 8;                 // steps there and back, averaged
  double retract_m = 2e-6;         // z away from the surface first
  double band = 0.02;              // settling band, a fraction of the step
};

struct AxisStep {
  double settling_time_s = 0, overshoot = 0, step_m = 0, final_error_m = 0;
  double noise_pp_m = 0;           // the sensor's spread at rest (one record)
  std::vector<double> t_s, position_m;  // the averaged response, relative to the start
};

struct StageCalibration {
  std::array<AxisStep, 3> axes;    // x, y, z
};

StageCalibration calibrate_stage(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock, const haptics::RigConfig& rig,
                                 const StageOptions& options = {});

// The 2 % settling time of an averaged step (exposed for tests): the last
// time the response is outside band * |step| around its final value (the
// mean of its last 30 %), and the overshoot past it as a fraction of the step.
AxisStep settle(const std::vector<double>& t_s, const std::vector<double>& x_m, double step_m, double band);

}  // namespace telenano::calibration
