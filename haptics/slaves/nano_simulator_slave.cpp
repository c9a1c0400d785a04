#include "haptics/slaves/nano_simulator_slave.hpp"

#include <cmath>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/params/dynamics_params.hpp"

namespace telenano::haptics {

namespace {
// The z stage starts at mid-travel (its drive is limited to the travel
// [0, range]), so the probe's gap at x_s = 0 is the start gap plus that.
double z_start_m(const physics::Params& params) { return physics::piezo_stage_config(params).axes[2].range_m / 2; }

physics::ProbeSimulatorOptions probe_options(const physics::Params& params, const NanoSimulatorOptions& o) {
  physics::ProbeSimulatorOptions p;
  p.model = o.contact_model;
  p.stepping = physics::CantileverStepping::quasi_static;
  p.initial_gap_m = o.initial_gap_m + z_start_m(params);
  p.seed = o.seed;
  p.temperature_K = o.thermal_noise ? params.environment.temperature_K : 0.0;
  return p;
}
}  // namespace

NanoSimulatorSlave::NanoSimulatorSlave(const physics::Params& params, const NanoSimulatorOptions& options)
    : probe_(params, probe_options(params, options)),
      surface_(options.surface),
      k_c_(params.cantilever.stiffness_N_per_m),
      S_m_per_V_(params.electronics.sensitivity_m_per_V) {
  if (!(options.initial_gap_m > probe_.law().contact_gap_m()))
    throw InputError("nano simulator: the initial gap must be above the contact distance a0");
  const physics::PiezoStageConfig stage = physics::piezo_stage_config(params, options.seed);
  const double range = stage.axes[2].range_m;
  offset_x_m_ = stage.axes[0].range_m / 2 - options.x0_m;
  offset_y_m_ = stage.axes[1].range_m / 2 - options.y0_m;
  x_ref_m_ = options.x0_m, y_ref_m_ = options.y0_m;
  z_reference_m_ = z_start_m(params);
  probe_.reset(z_reference_m_, x_ref_m_ + offset_x_m_, y_ref_m_ + offset_y_m_, surface_height_m(x_ref_m_, y_ref_m_));

  specs_.name = "nano simulator";
  specs_.z_min_m = 0;
  specs_.z_max_m = range;
  specs_.position_resolution_m =
      stage.closed_loop ? stage.axes[2].sensor_resolution_m : stage.axes[2].open_loop_resolution_m;
  specs_.k_c_N_per_m = k_c_;
  specs_.S_m_per_V = S_m_per_V_;
  specs_.deflection_limit_V = probe_.electronics().saturation_V;
  specs_.force_resolution_N = params.electronics.noise_pp_V * k_c_ * S_m_per_V_;
  specs_.simulated = true;
  read_out();
  if (options.preload_N > 0) approach_to(options.preload_N);
}

// The automatic approach before teleoperation (Sec. 6.7.2): the stage
// position at which the tip, arriving from far away, presses with the
// preload, by bisection (the equilibrium force grows with z past the jump).
void NanoSimulatorSlave::approach_to(double preload_N) {
  const double limit = specs_.deflection_limit_V * S_m_per_V_ * k_c_;
  if (!(preload_N < limit)) throw InputError("nano simulator: the preload exceeds the deflection range");
  const double x = x_ref_m_ + offset_x_m_, y = y_ref_m_ + offset_y_m_, h = surface_height_m(x_ref_m_, y_ref_m_);
  const double z0 = probe_.truth().stage_position_m;
  double lo = z0, hi = z0 + probe_.truth().base_gap_m + preload_N / k_c_ * 2 + 10e-9;
  probe_.reset(hi, x, y, h);
  if (probe_.truth().force_N < preload_N) throw InputError("nano simulator: the approach did not reach the preload");
  for (int i = 0; i < 60 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    probe_.reset(mid, x, y, h);
    (probe_.truth().force_N >= preload_N ? hi : lo) = mid;
  }
  probe_.reset(hi, x, y, h);
  z_reference_m_ = hi;
  read_out();
}

double NanoSimulatorSlave::surface_height_m(double x_m, double y_m) const noexcept {
  return surface_ ? core::sample_bilinear(*surface_, x_m, y_m) : 0.0;
}

void NanoSimulatorSlave::set_xy(double x_m, double y_m) noexcept {
  if (std::isfinite(x_m) && std::isfinite(y_m)) x_ref_m_ = x_m, y_ref_m_ = y_m;
}

void NanoSimulatorSlave::command_stage(double x_m, double y_m, double z_m) noexcept {
  if (std::isfinite(x_m) && std::isfinite(y_m)) x_ref_m_ = x_m - offset_x_m_, y_ref_m_ = y_m - offset_y_m_;
  if (std::isfinite(z_m)) z_reference_m_ = z_m;
}

void NanoSimulatorSlave::advance(double, double dt_s) noexcept {
  // The surface under the tip where the lateral stage is now.
  const Eigen::Vector3d at = probe_.stage_position_m();
  const double h = surface_height_m(at[0] - offset_x_m_, at[1] - offset_y_m_);
  probe_.step(dt_s, z_reference_m_, x_ref_m_ + offset_x_m_, y_ref_m_ + offset_y_m_, h);
  read_out();
}

double NanoSimulatorSlave::deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts) {
  if (!(rate_hz > 0) || n == 0) throw InputError("nano simulator: a burst needs a positive rate and length");
  volts.assign(n, 0.0);
  probe_.deflection_burst_V(1.0 / rate_hz, n, volts.data());
  advance(0.0, double(n) / rate_hz);
  return 1.0 / rate_hz;
}

void NanoSimulatorSlave::read_out() noexcept {
  const physics::ProbeReading r = probe_.reading();
  const physics::ProbeTruth& t = probe_.truth();
  sample_.z_m = r.stage_measured_m;
  sample_.deflection_V = r.deflection_V;
  sample_.deflection_saturated = r.deflection_saturated;
  sample_.force_N = r.force_from_reading_N;
  const Eigen::Vector3d sensed = probe_.stage_measured_m();
  sample_.x_m = sensed[0] - offset_x_m_;
  sample_.y_m = sensed[1] - offset_y_m_;
  const Eigen::Vector3d at = probe_.stage_position_m();
  truth_.gap_m = t.gap_m;
  truth_.deflection_m = t.deflection_m;
  truth_.force_N = t.force_N;
  truth_.tip_x_m = at[0] - offset_x_m_;
  truth_.tip_y_m = at[1] - offset_y_m_;
  truth_.surface_height_m = surface_height_m(truth_.tip_x_m, truth_.tip_y_m);
  truth_.contact = t.in_contact;
  truth_.stage_z_m = t.stage_position_m;
}

}  // namespace telenano::haptics
