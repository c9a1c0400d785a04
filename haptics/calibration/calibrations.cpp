#include "haptics/calibration/calibrations.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "physics/probe/deflection_electronics.hpp"
#include "physics/probe/thermal_mode.hpp"

namespace telenano::calibration {

namespace {

std::string fmt(double x) { return json::format_number(x); }

haptics::SlaveSample measured(haptics::SlaveDevice& slave, const char* during) {
  const haptics::SlaveSample s = slave.measure();
  if (s.fault) throw InputError(std::string(during) + ": the slave faulted (" + slave.status().fault_message + ") and retreated");
  return s;
}

}  // namespace

// ---- Deflection (Fig. 3.5) ------------------------------------------------------

DeflectionCalibration calibrate_deflection(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock,
                                           const haptics::RigConfig& rig, const DeflectionOptions& o) {
  DeflectionCalibration c;
  c.approach = haptics::approach_surface(slave, clock, rig.approach, rig.limits, o.start_gap_m);
  c.free_V = c.approach.baseline_V;
  // Approach-retract: in at the ramp speed until the reading has risen by
  // target_V (or the soft limit), then out to the start.
  const double start = measured(slave, "deflection").z_m;
  const double step = o.speed_m_per_s * clock.tick_s();
  // Press no further than 90 % of the amplifier's range from where the free line sits.
  const double target = std::min(o.target_V, 0.9 * rig.bridge.amplifier_limit_V - c.free_V);
  if (!(target > 1.0))
    throw InputError("deflection: the free cantilever reads " + fmt(c.free_V) + " V, too near the amplifier's " +
                     fmt(rig.bridge.amplifier_limit_V) + " V to press: null the bridge first (V_off)");
  double z = start;
  bool in = true;
  for (int guard = 0; guard < 50000000; ++guard) {
    z += in ? step : -step;
    slave.command_z(z);
    clock.tick();
    const haptics::SlaveSample s = measured(slave, "deflection");
    c.z_m.push_back(s.z_m);
    c.deflection_V.push_back(s.deflection_V);
    if (in && (s.deflection_V - c.free_V >= target || z >= c.approach.soft_limit_z_m)) in = false;
    if (!in && z <= start) break;
  }
  // z on V: the LVDT's noise stays in the dependent variable (no dilution).
  physics::ScaleCalibrationOptions fit;
  fit.saturation_V = rig.bridge.amplifier_limit_V;
  fit.regress_z_on_V = true;
  const physics::ScaleCalibration sc = physics::calibrate_scale(c.z_m, c.deflection_V, fit);
  c.S_m_per_V = sc.scale_m_per_V;
  c.S_uncertainty_m_per_V = sc.scale_sigma_m_per_V;
  c.slope_V_per_m = sc.slope_V_per_m;
  c.rms_residual_m = sc.rms_residual_V;
  c.points_used = sc.points_used;
  // Eq. 3.2 with the free line at zero.
  // (the free line: the approach's baseline, the median of free readings).
  c.V_off_V = rig.bridge.offset_V - c.free_V / rig.bridge.gain_2;
  return c;
}

// ---- Spring constant (thermal noise) -------------------------------------------

SpringCalibration calibrate_spring_constant(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock,
                                            const haptics::RigConfig& rig, const SpringOptions& o) {
  if (o.expected_resonance_Hz > 0 && o.expected_resonance_Hz > 0.8 * 0.5 * o.rate_hz)
    throw InputError("spring-constant: the cantilever's resonance (" + fmt(o.expected_resonance_Hz) +
                     " Hz) is not below 0.8 of the Nyquist frequency of " + fmt(o.rate_hz) +
                     " Hz sampling: the thermal peak would alias (sample faster: --rate-hz)");
  SpringCalibration c;
  c.S_m_per_V = rig.bridge.sensitivity_m_per_V;
  c.temperature_K = o.temperature_K;
  // Free: away from the surface, settled.
  const haptics::SlaveSample now = measured(slave, "spring-constant");
  haptics::move_z(slave, clock, now.z_m - o.retract_m, 20e-6, 0.1);
  std::vector<double> volts;
  const double dt = slave.deflection_burst(o.rate_hz, o.samples, volts);
  c.rate_hz = 1.0 / dt;
  c.samples = volts.size();
  std::size_t segment = 4096;
  while (segment > 256 && volts.size() < 16 * segment) segment /= 2;
  c.spectrum = welch_psd(volts, dt, segment);
  const double f_min = 5 * c.spectrum.bin_Hz;
  c.fit = fit_resonance(c.spectrum, o.expected_resonance_Hz, f_min, 12, 0);
  if (c.fit.f0_Hz > 0.9 * 0.5 * c.rate_hz)
    throw InputError("spring-constant: the fitted resonance " + fmt(c.fit.f0_Hz) + " Hz is at the Nyquist frequency of " +
                     fmt(c.rate_hz) + " Hz sampling: aliased, sample faster");
  const double zeta2 = c.S_m_per_V * c.S_m_per_V * c.fit.mode_variance;
  c.k_c_N_per_m = physics::kFirstModeShare * physics::kBoltzmann_J_per_K * o.temperature_K / zeta2;
  const double rel_fit = c.fit.mode_variance_sigma / c.fit.mode_variance;
  c.k_c_uncertainty_N_per_m = c.k_c_N_per_m * std::hypot(rel_fit, 2 * o.S_relative_uncertainty);
  return c;
}

// ---- Stage (Fig. 3.17) -----------------------------------------------------------

AxisStep settle(const std::vector<double>& t, const std::vector<double>& x, double step, double band) {
  AxisStep a;
  a.step_m = step;
  a.t_s = t, a.position_m = x;
  const std::size_t n = x.size();
  if (n < 10) return a;
  double final_value = 0;
  const std::size_t tail = n - n * 3 / 10;
  for (std::size_t i = tail; i < n; ++i) final_value += x[i];
  final_value /= double(n - tail);
  double peak = 0;
  const double sign = step < 0 ? -1 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    peak = std::max(peak, sign * (x[i] - final_value));
    if (std::abs(x[i] - final_value) > band * std::abs(step)) a.settling_time_s = t[i];
  }
  a.overshoot = step != 0 ? peak / std::abs(step) : 0;
  a.final_error_m = final_value - step;
  return a;
}

StageCalibration calibrate_stage(haptics::SlaveDevice& slave, haptics::ProcedureClock& clock,
                                 const haptics::RigConfig&, const StageOptions& o) {
  StageCalibration c;
  const haptics::SlaveSample start = measured(slave, "stage");
  haptics::move_z(slave, clock, start.z_m - o.retract_m, 20e-6, 0.1);
  const haptics::SlaveSample base = measured(slave, "stage");
  const std::size_t n = static_cast<std::size_t>(std::ceil(o.record_s / clock.tick_s()));
  // One axis group at a time: xy together (Fig. 3.17), then z away and back.
  for (int group = 0; group < 2; ++group) {
    std::array<std::vector<double>, 3> sum;
    for (auto& v : sum) v.assign(n, 0.0);
    std::vector<double> t(n);
    double noise_pp[3] = {0, 0, 0};
    for (int r = 0; r < o.repeats; ++r) {
      const double sign = r % 2 == 0 ? 1.0 : -1.0;  // there, then back
      const haptics::SlaveSample s0 = measured(slave, "stage");
      const double x0 = s0.x_m, y0 = s0.y_m, z0 = s0.z_m;
      if (group == 0) {
        slave.set_xy(x0 + sign * o.step_m, y0 + sign * o.step_m);
      } else {
        slave.command_z(z0 - sign * o.step_m);  // away from the sample first
      }
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (std::size_t i = 0; i < n; ++i) {
        if (group == 0) slave.set_xy(x0 + sign * o.step_m, y0 + sign * o.step_m);
        else slave.command_z(z0 - sign * o.step_m);
        clock.tick();
        const haptics::SlaveSample s = measured(slave, "stage");
        t[i] = double(i + 1) * clock.tick_s();
        const double d[3] = {sign * (s.x_m - x0), sign * (s.y_m - y0), -sign * (s.z_m - z0)};
        for (int a = 0; a < 3; ++a) {
          sum[std::size_t(a)][i] += d[a];
          if (i >= n / 2) lo[a] = std::min(lo[a], d[a]), hi[a] = std::max(hi[a], d[a]);
        }
      }
      for (int a = 0; a < 3; ++a) noise_pp[a] = std::max(noise_pp[a], hi[a] - lo[a]);
    }
    for (int a = group == 0 ? 0 : 2; a < (group == 0 ? 2 : 3); ++a) {
      for (double& v : sum[std::size_t(a)]) v /= o.repeats;
      c.axes[std::size_t(a)] = settle(t, sum[std::size_t(a)], o.step_m, o.band);
      c.axes[std::size_t(a)].noise_pp_m = noise_pp[a];
    }
  }
  (void)base;
  return c;
}

}  // namespace telenano::calibration
