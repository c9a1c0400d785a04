#include "haptics/link/model_mediated.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::link {

EstimatorConfig estimator_config(const haptics::SlaveSpecs& specs, double force_limit_N) {
  EstimatorConfig c;
  // The deflection noise is given peak to peak: a tick-to-tick step of the
  // noise alone stays below it, so 1.5 of it marks a jump.
  const double noise = std::max(specs.force_resolution_N, 1e-4 * force_limit_N);
  c.contact_force_N = noise;
  c.jump_force_N = 1.5 * noise;
  c.min_spread_m = std::max(2 * specs.position_resolution_m, 1e-11);
  return c;
}

EnvironmentEstimate sweep_model(const LocalModel& model, const EstimatorConfig& config, double probe_force_N) {
  haptics::NanoSimulatorSlave m(*model.params, model.options);
  EnvironmentEstimator estimator(config);
  const double dt = 1e-3, z0 = m.truth().stage_z_m;
  const double k_c = m.specs().k_c_N_per_m;
  const double depth = model.options.initial_gap_m + 2 * probe_force_N / k_c;
  const double dz = std::max(depth / 2000, 1e-12);
  double z = z0, t = 0;
  auto tick = [&](double next_z) {
    z = next_z;
    m.command_z(z);
    m.advance(t, dt);
    t += dt;
    estimator.update(z, m.truth().force_N, dt);
  };
  for (int i = 0; i < 20000 && m.truth().force_N < probe_force_N; ++i) tick(z + dz);
  if (!(m.truth().force_N >= probe_force_N)) throw InputError("model-mediated: the local model never reached the probe force");
  for (int i = 0; i < 20 && !estimator.estimate().adhesion_valid; ++i) tick(z);  // let the stage settle
  for (int i = 0; i < 40000 && z > z0 && !estimator.estimate().adhesion_valid; ++i) tick(z - dz);
  EnvironmentEstimate e = estimator.estimate();
  if (!e.stiffness_valid) throw InputError("model-mediated: the local model's contact line could not be fitted");
  if (!e.adhesion_valid) e.adhesion_N = 0;  // no adhesion in this model
  return e;
}

ModelMediatedMaster::ModelMediatedMaster(const SchemeParams& params, const haptics::SlaveSpecs& slave,
                                         const LocalModel& model)
    : MasterHalf(slave), params_(params) {
  if (!model.params) throw InputError("model-mediated: the local model needs a parameter set");
  model_ = std::make_unique<haptics::NanoSimulatorSlave>(*model.params, model.options);
  const double limit = slave.deflection_limit_V * slave.k_c_N_per_m * slave.S_m_per_V;
  const double probe = model.probe_force_N > 0 ? model.probe_force_N : 0.25 * limit;
  model_contact_ = sweep_model(model, estimator_config(slave, limit), probe);
  model_z0_m_ = model_->truth().stage_z_m;
}

void ModelMediatedMaster::begin(const SlaveStream& first) noexcept {
  last_ = first;
  slave_z0_m_ = first.z_target_m;
}

void ModelMediatedMaster::step(double z_command_m, double dt_s, MasterStream& out) noexcept {
  // Take up the slave's estimates: first order with time constant tau, the surface also rate limited.
  const double a = std::clamp(dt_s / std::max(params_.model_update_time_s, dt_s), 0.0, 1.0);
  // The surface moves only on the slave's fitted contact line (it sends a
  // stiffness then), the kind of estimate the model's sweep gives. Before
  // that the slave's surface is where its noisy force first crossed a
  // threshold (the snap-in): on touch-mica, held in adhesive contact, it
  // never fits a line, and aligning its 9.18 nm snap-in with the model's
  // 10.49 nm line put the model 1.3 nm deeper than the slave (+9.5 nN
  // rendered, -10 nN measured: force ratio -0.97, docs/network.md). Until
  // a line comes the model stays where it started, with the slave.
  if ((last_.flags & kSlaveFlagSurface) && last_.est_stiffness_N_per_m > 0) {
    const double target = (model_contact_.surface_z_m - model_z0_m_) - (last_.est_surface_z_m - slave_z0_m_);
    const double max_step = params_.model_max_surface_rate_m_per_s * dt_s;
    shift_m_ += std::clamp(a * (target - shift_m_), -max_step, max_step);
    if (last_.est_stiffness_N_per_m > 0 && model_contact_.stiffness_N_per_m > 0) {
      const double ratio = std::clamp(last_.est_stiffness_N_per_m / model_contact_.stiffness_N_per_m, 0.1, 10.0);
      stiffness_scale_ += a * (ratio - stiffness_scale_);
    }
  }
  if ((last_.flags & kSlaveFlagAdhesion) && model_contact_.adhesion_N > 0) {
    const double ratio = std::clamp(last_.est_adhesion_N / model_contact_.adhesion_N, 0.0, 10.0);
    adhesion_scale_ += a * (ratio - adhesion_scale_);
  }
  model_->command_z(z_command_m - slave_z0_m_ + model_z0_m_ + shift_m_);
  model_->advance(t_s_, dt_s);
  t_s_ += dt_s;
  out.z_command_m = z_command_m;
}

haptics::SlaveSample ModelMediatedMaster::rendered() const noexcept {
  const double F = model_->truth().force_N;
  haptics::SlaveSample s;
  s.force_N = F * (F >= 0 ? stiffness_scale_ : adhesion_scale_);
  s.deflection_V = k_c_ > 0 && S_m_per_V_ > 0 ? s.force_N / (k_c_ * S_m_per_V_) : 0.0;
  s.z_m = model_->truth().stage_z_m - model_z0_m_ - shift_m_ + slave_z0_m_;
  return s;
}

haptics::SlaveTruth ModelMediatedMaster::truth() const noexcept {
  haptics::SlaveTruth t = model_->truth();
  t.force_N = rendered().force_N;
  t.stage_z_m = t.stage_z_m - model_z0_m_ - shift_m_ + slave_z0_m_;
  return t;
}

double ModelMediatedSlave::step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept {
  estimator_.update(z_reference_m_, measured.force_N, dt_s);
  const EnvironmentEstimate& e = estimator_.estimate();
  out.est_surface_z_m = e.surface_z_m;
  out.est_stiffness_N_per_m = e.stiffness_valid ? e.stiffness_N_per_m : 0.0;
  out.est_adhesion_N = e.adhesion_N;
  if (e.surface_valid) out.flags |= kSlaveFlagSurface;
  if (e.adhesion_valid) out.flags |= kSlaveFlagAdhesion;
  z_reference_m_ = z_command_m_;
  return z_command_m_;
}

}  // namespace telenano::link
