#include "haptics/nano_simulator_slave.hpp"

#include <cmath>

#include "physics/dynamics_params.hpp"
#include "physics/error.hpp"
#include "physics/height_map_ops.hpp"

namespace telenano::haptics {

NanoSimulatorSlave::NanoSimulatorSlave(const physics::Params& params, const NanoSimulatorOptions& options)
    : law_(std::make_unique<physics::TipSampleLaw>(params, options.contact_model)),
      cantilever_(physics::cantilever_mode(params)),
      electronics_(physics::deflection_electronics(params)),
      noise_(options.seed),
      surface_(options.surface),
      k_c_(params.cantilever.stiffness_N_per_m),
      S_m_per_V_(params.electronics.sensitivity_m_per_V),
      noise_sigma_V_(params.electronics.noise_pp_V / 6.0) {  // Gaussian, 99.7 % within the peak-to-peak
  if (!(options.initial_gap_m > law_->contact_gap_m()))
    throw InputError("nano simulator: the initial gap must be above the contact distance a0");
  // The z axis of the stage (the lateral axes are set directly: tactile
  // scans are slow next to their 25 ms settling).
  const physics::PiezoStageConfig stage = physics::piezo_stage_config(params, options.seed + 1);
  const physics::StageAxisConfig& z_axis = stage.axes[2];
  control_period_s_ = 1.0 / stage.control_rate_Hz;
  stage_ = physics::StageAxis(z_axis, control_period_s_, stage.closed_loop, options.seed + 2);
  z0_m_ = z_axis.range_m / 2;
  stage_.reset(z0_m_);
  z_reference_m_ = z0_m_;

  specs_.name = "nano simulator";
  specs_.z_min_m = 0;
  specs_.z_max_m = z_axis.range_m;
  specs_.position_resolution_m = stage.closed_loop ? z_axis.sensor_resolution_m : z_axis.open_loop_resolution_m;
  specs_.k_c_N_per_m = k_c_;
  specs_.S_m_per_V = S_m_per_V_;
  specs_.deflection_limit_V = electronics_.saturation_V;
  specs_.force_resolution_N = params.electronics.noise_pp_V * k_c_ * S_m_per_V_;
  specs_.simulated = true;

  // The datum: the base gap is initial_gap at the start position.
  x_m_ = options.x0_m, y_m_ = options.y0_m;
  datum_m_ = options.initial_gap_m + surface_height_m(x_m_, y_m_);
  tip_.gap_m = options.initial_gap_m;
  tip_.interaction = law_->initial_state(options.initial_gap_m);
  settle_and_read();
  if (options.preload_N > 0) approach_to(options.preload_N);
}

// The automatic approach: lower the base (move the datum; the stage stays
// at mid-travel) in 0.1 nm steps, the tip following its branch, until the
// force reaches the preload; then refine the last step by bisection.
void NanoSimulatorSlave::approach_to(double preload_N) {
  const double step = 0.1e-9;
  const double limit = electronics_.saturation_V * S_m_per_V_ * k_c_;
  if (!(preload_N < limit)) throw InputError("nano simulator: the preload exceeds the deflection range");
  for (int i = 0; i < 10000000 && last_force_N_ < preload_N; ++i) {
    datum_m_ -= step;
    settle_and_read();
  }
  if (last_force_N_ < preload_N) throw InputError("nano simulator: the approach did not reach the preload");
  double lo = datum_m_, hi = datum_m_ + step;  // force >= preload at lo, < at hi
  for (int i = 0; i < 40; ++i) {
    const physics::CantileverState saved = tip_;
    datum_m_ = 0.5 * (lo + hi);
    settle_and_read();
    (last_force_N_ >= preload_N ? lo : hi) = datum_m_;
    if (i < 39) tip_ = saved;
  }
  datum_m_ = lo;
  settle_and_read();
}

double NanoSimulatorSlave::surface_height_m(double x_m, double y_m) const noexcept {
  return surface_ ? physics::sample_bilinear(*surface_, x_m, y_m) : 0.0;
}

double NanoSimulatorSlave::base_gap_m() const noexcept {
  return datum_m_ - (stage_.position_m() - z0_m_) - surface_height_m(x_m_, y_m_);
}

void NanoSimulatorSlave::set_xy(double x_m, double y_m) noexcept {
  if (std::isfinite(x_m) && std::isfinite(y_m)) x_m_ = x_m, y_m_ = y_m;
}

void NanoSimulatorSlave::advance(double, double dt_s) noexcept {
  // The stage's own controller runs at its control rate; the tip force
  // loads it (F/k_s, negligible for a stiff stage but kept).
  pending_s_ += dt_s;
  while (pending_s_ >= control_period_s_) {
    stage_.tick(z_reference_m_, last_force_N_);
    pending_s_ -= control_period_s_;
  }
  settle_and_read();
}

// The tip at its quasi-static equilibrium for the new base gap, then the
// sensors: the LVDT's z and the amplified deflection with its noise.
void NanoSimulatorSlave::settle_and_read() noexcept {
  const double base = base_gap_m();
  cantilever_.settle(*law_, base, tip_);
  const double zeta = physics::deflection_m(tip_, base);
  last_force_N_ = k_c_ * zeta;
  const double noise_V = noise_sigma_V_ > 0 ? noise_sigma_V_ * noise_.gaussian() : 0.0;
  const physics::DeflectionReading reading = physics::read_deflection(electronics_, zeta, noise_V);
  sample_.z_m = stage_.measured_m();
  sample_.deflection_V = reading.output_V;
  sample_.deflection_saturated = reading.saturated;
  sample_.F_s_N = k_c_ * S_m_per_V_ * reading.output_V;
  truth_.gap_m = tip_.gap_m;
  truth_.deflection_m = zeta;
  truth_.force_N = last_force_N_;
  truth_.surface_height_m = surface_height_m(x_m_, y_m_);
  truth_.contact = tip_.interaction.in_contact;
  truth_.x_m = x_m_;
  truth_.y_m = y_m_;
  truth_.stage_z_m = stage_.position_m();
}

}  // namespace telenano::haptics
