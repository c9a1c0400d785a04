#include "physics/params/dynamics_params.hpp"

namespace telenano::physics {

CantileverMode cantilever_mode(const Params& p) {
  return {p.cantilever.stiffness_N_per_m, p.cantilever.resonance_Hz, p.cantilever.quality_factor};
}

CantileverGeometry cantilever_geometry(const Params& p) {
  return {p.cantilever.length_x_m, p.cantilever.length_y_m, p.cantilever.length_z_m, p.cantilever.thickness_m};
}

DeflectionElectronicsParams deflection_electronics(const Params& p) {
  DeflectionElectronicsParams e;
  e.gain_first = p.electronics.gain_1;
  e.gain_second = p.electronics.gain_2;
  e.offset_V = p.electronics.offset_V;
  e.saturation_V = p.electronics.saturation_V;
  e.bridge_sensitivity_V_per_m = 1.0 / (p.electronics.sensitivity_m_per_V * e.gain_first * e.gain_second);
  return e;
}

PiezoStageConfig piezo_stage_config(const Params& p, std::uint64_t seed) {
  const StageParams& s = p.stage;
  PiezoStageConfig c;
  c.closed_loop = s.control == StageControl::closed_loop;
  c.seed = seed;
  const double f[3] = {s.resonance_x_Hz, s.resonance_y_Hz, s.resonance_z_Hz};
  const double ts[3] = {s.settling_time_xy_s, s.settling_time_xy_s, s.settling_time_z_s};
  for (int i = 0; i < 3; ++i) {
    StageAxisConfig& a = c.axes[i];
    a.resonance_Hz = f[i];
    a.quality_factor = s.quality_factor;
    a.range_m = s.range_m;
    a.integral_gain_per_s = 4.0 / ts[i];
    a.sensor_resolution_m = s.sensor_resolution_m;
    a.sensor_noise_pp_m = s.noise_pp_m;
    a.open_loop_resolution_m = s.open_loop_resolution_m;
    a.hysteresis_fraction = s.hysteresis_open_loop_fraction;
    a.sensor_hysteresis_fraction = s.hysteresis_closed_loop_fraction;
    a.creep_per_decade = s.creep_per_decade;
    a.drift_m_per_s = s.drift_m_per_s;
  }
  return c;
}

ForceCurveOptions force_curve_options(const Params& p, ForceCurveMode mode) {
  ForceCurveOptions o;
  o.mode = mode;
  o.speed_m_per_s = p.force_curve.speed_m_per_s;
  o.start_gap_m = p.force_curve.start_gap_m;
  o.max_load_N = p.force_curve.max_load_N;
  o.step_m = p.force_curve.step_m;
  return o;
}

}  // namespace telenano::physics
