#include "physics/probe/probe_simulator.hpp"

#include <algorithm>

#include "physics/params/dynamics_params.hpp"

namespace telenano::physics {

ProbeSimulator::ProbeSimulator(const Params& p, const ProbeSimulatorOptions& o)
    : law_(p, o.model),
      cantilever_(cantilever_mode(p)),
      electronics_(deflection_electronics(p)),
      stage_(piezo_stage_config(p, o.seed)),
      options_(o),
      noise_(o.seed ^ 0x5eed5eedULL),
      thermal_(cantilever_mode(p), o.temperature_K, core::derive_seed(o.seed, 0x7e41)),
      noise_pp_V_(p.electronics.noise_pp_V) {
  reset(0.0);
}

void ProbeSimulator::reset(double stage_z_m, double x_m, double y_m, double surface_height_m) noexcept {
  xy_[0] = x_m;
  xy_[1] = y_m;
  surface_ = surface_height_m;
  stage_.reset(Eigen::Vector3d(x_m, y_m, stage_z_m));
  base_gap_m_ = options_.initial_gap_m - stage_.position_m()[2] - surface_height_m;
  // Arrive from far away: state of a tip that came down to this gap.
  state_ = CantileverState{};
  state_.gap_m = base_gap_m_;
  state_.interaction = law_.initial_state(base_gap_m_);
  cantilever_.settle(law_, base_gap_m_, state_);
  truth_ = ProbeTruth{};
  if (options_.temperature_K > 0) {
    thermal_.set_extra_stiffness(-law_.evaluate(state_.gap_m, state_.interaction).gradient_N_per_m);
    thermal_.randomize();
  }
  update_outputs();
}

void ProbeSimulator::step_thermal(double dt_s) noexcept {
  if (!(options_.temperature_K > 0)) return;
  // A contact stiffens the mode by -dF/dh at the equilibrium.
  thermal_.set_extra_stiffness(-law_.evaluate(state_.gap_m, state_.interaction).gradient_N_per_m);
  thermal_.step(dt_s);
}

void ProbeSimulator::deflection_burst_m(double dt_s, std::size_t n, double* out_m) noexcept {
  const double equilibrium_m = state_.gap_m - base_gap_m_;
  for (std::size_t i = 0; i < n; ++i) {
    step_thermal(dt_s);
    out_m[i] = equilibrium_m + (options_.temperature_K > 0 ? thermal_.deflection_m() : 0.0);
  }
}

void ProbeSimulator::deflection_burst_V(double dt_s, std::size_t n, double* out_V) noexcept {
  deflection_burst_m(dt_s, n, out_V);
  for (std::size_t i = 0; i < n; ++i) {
    const double noise = noise_pp_V_ > 0 ? noise_pp_V_ * (noise_.uniform() - 0.5) : 0.0;
    out_V[i] = read_deflection(electronics_, out_V[i], noise).output_V;
  }
}

void ProbeSimulator::step(double dt_s, double z_ref, double x_ref, double y_ref, double surface_height_m) noexcept {
  if (!(dt_s > 0.0)) return;
  xy_[0] = x_ref;
  xy_[1] = y_ref;
  surface_ = surface_height_m;
  stage_.step(dt_s, Eigen::Vector3d(x_ref, y_ref, z_ref), Eigen::Vector3d(0.0, 0.0, truth_.force_N));
  const double base_before = base_gap_m_;
  base_gap_m_ = options_.initial_gap_m - stage_.position_m()[2] - surface_height_m;
  if (options_.stepping == CantileverStepping::quasi_static) {
    if (cantilever_.settle(law_, base_gap_m_, state_).jumped) ++truth_.jumps;
  } else {
    if (cantilever_.step(law_, base_before, base_gap_m_, dt_s, state_).substep_limit_hit) ++truth_.substep_limit_hits;
  }
  step_thermal(dt_s);
  update_outputs();
}

void ProbeSimulator::update_outputs() noexcept {
  const double k = cantilever_.params().stiffness_N_per_m;
  truth_.stage_position_m = stage_.position_m()[2];
  truth_.base_gap_m = base_gap_m_;
  truth_.gap_m = state_.gap_m;
  truth_.deflection_m = state_.gap_m - base_gap_m_;
  truth_.force_N = k * truth_.deflection_m;
  truth_.in_contact = state_.interaction.in_contact || state_.gap_m <= law_.contact_gap_m();
  truth_.meniscus = state_.interaction.meniscus;
  // Deflection noise: uniform within the peak-to-peak of the set (e_c, Sec. 5.1.1).
  const double noise = noise_pp_V_ > 0 ? noise_pp_V_ * (noise_.uniform() - 0.5) : 0.0;
  truth_.thermal_deflection_m = options_.temperature_K > 0 ? thermal_.deflection_m() : 0.0;
  const DeflectionReading r = read_deflection(electronics_, truth_.deflection_m + truth_.thermal_deflection_m, noise);
  reading_.deflection_V = r.output_V;
  reading_.deflection_saturated = r.saturated;
  reading_.force_from_reading_N = k * deflection_from_output_m(r.output_V, true_scale_m_per_V(electronics_));
  reading_.stage_measured_m = stage_.measured_m()[2];
}

}  // namespace telenano::physics
