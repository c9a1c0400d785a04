#include "haptics/control/scaling.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "physics/params/params.hpp"

namespace telenano::haptics {

double ImpedanceScaling::scaled_force_N(double x, double v, double a) const {
  const double a2 = alpha_p * alpha_p;
  return a2 * a2 * m_c_kg * a + a2 * b_c_N_s_per_m * v + a2 * k_c_N_per_m * x;  // Eq. 5.2
}

namespace {
void require_positive(const char* name, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw InputError(std::string(name) + " = " + json::format_number(v) + " must be > 0");
}
}  // namespace

SlaveLimits slave_limits(const physics::Params& p) {
  // The thesis' typical span -0.6 .. 2.6 uN is 10 V k_c S with the
  // attractive side at 0.6/2.6 of it (Sec. 5.1.1).
  constexpr double kAttractiveShare = 0.6 / 2.6;
  SlaveLimits s;
  s.k_c_N_per_m = p.cantilever.stiffness_N_per_m;
  s.S_m_per_V = p.electronics.sensitivity_m_per_V;
  s.deflection_limit_V = p.electronics.saturation_V;
  s.noise_pp_V = p.electronics.noise_pp_V;
  s.closed_loop = p.stage.control == physics::StageControl::closed_loop;
  s.delta_p_m = std::max(1e-12, s.closed_loop ? p.stage.sensor_resolution_m : p.stage.open_loop_resolution_m);
  s.f_s_max_N = s.deflection_limit_V * s.k_c_N_per_m * s.S_m_per_V;
  s.f_s_min_N = -s.f_s_max_N * kAttractiveShare;
  s.delta_max_m = std::min(s.delta_max_m, s.deflection_limit_V * s.S_m_per_V);
  return s;
}

ScalingReport compute_scaling(const SlaveLimits& s, const MasterLimits& m, double feature_length_m) {
  require_positive("H_m + delta_max_m", s.H_m + s.delta_max_m);
  require_positive("delta_p_m", s.delta_p_m);
  require_positive("k_c_N_per_m", s.k_c_N_per_m);
  require_positive("S_m_per_V", s.S_m_per_V);
  require_positive("deflection_limit_V", s.deflection_limit_V);
  require_positive("noise_pp_V", s.noise_pp_V);
  require_positive("master range_m", m.range_m);
  require_positive("master delta_p_m", m.delta_p_m);
  require_positive("master delta_f_N", m.delta_f_N);
  if (!(s.H_m >= 0) || !(s.delta_max_m >= 0)) throw InputError("H_m and delta_max_m must be >= 0");
  if (!(s.f_s_max_N > s.f_s_min_N)) throw InputError("f_s_max_N must be greater than f_s_min_N");
  if (!(m.f_max_N > m.f_min_N)) throw InputError("master f_max_N must be greater than f_min_N");
  if (!(feature_length_m >= 0) || !(m.bandwidth_Hz >= 0)) throw InputError("feature length and bandwidth must be >= 0");

  ScalingReport r;
  // Slave resolutions and ranges (Sec. 5.1.1).
  r.slave_range_m = s.H_m + s.delta_max_m;
  r.delta_max_limit_m = s.deflection_limit_V * s.S_m_per_V;
  r.force_noise_N = s.noise_pp_V * s.k_c_N_per_m * s.S_m_per_V;
  r.force_step_N = s.k_c_N_per_m * s.delta_p_m;
  r.delta_f_N = r.force_noise_N + (s.closed_loop ? r.force_step_N : 0.0);
  r.f_s_limit_N = s.deflection_limit_V * s.k_c_N_per_m * s.S_m_per_V;
  // Step counts (Eq. 5.4); 20 k_c S is the full +-10 V deflection span.
  r.N_p = r.slave_range_m / s.delta_p_m;
  r.N_f = 2.0 * r.f_s_limit_N / r.delta_f_N;
  r.master_N_p = m.range_m / m.delta_p_m;
  r.master_N_f = (m.f_max_N - m.f_min_N) / m.delta_f_N;
  // Factor selection: alpha_p = L (Eq. 5.3, first line), then each rule's alpha_f.
  r.L = r.slave_range_m / m.range_m;
  const double slave_span = s.f_s_max_N - s.f_s_min_N;
  auto rule = [&](double alpha_f) {
    ScalingRule x;
    x.alpha_p = r.L;
    x.alpha_f = alpha_f;
    x.master_force_span_N = alpha_f * slave_span;
    return x;
  };
  r.structural = rule(1.0 / r.L);
  r.surface = rule(1.0 / (r.L * r.L));
  r.heuristic = rule((m.f_max_N - m.f_min_N) / slave_span);  // Eq. 5.3, second line
  // Eq. 5.6.
  r.feature_length_m = feature_length_m;
  r.bandwidth_Hz = m.bandwidth_Hz;
  r.speed_limit_m_per_s = scan_speed_limit(feature_length_m, m.bandwidth_Hz);
  return r;
}

}  // namespace telenano::haptics
