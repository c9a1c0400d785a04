// Model-mediated teleoperation (Mitra & Niemeyer, "Model-mediated
// telemanipulation", Int. J. Robotics Research 27(2), 2008; for AFM
// nanomanipulation, the ISIR group: Bolopion, Xie, Haliyo & Régnier,
// "Haptic teleoperation for 3-D microassembly of spherical objects",
// IEEE/ASME Trans. Mechatronics 17(1), 2012). The master's controller
// closes its loop on a local Nano Simulator, with no delay in it at all:
// whatever the delay and loss, the operator's loop is the single-process
// loop, stable as that one. The slave tracks the master's z commands (as
// with `none`) and estimates its environment from its measurements
// (environment_estimator.hpp); the estimates come back with every
// datagram and the local model takes them up:
//  - surface height: the model's surface moves to the estimated one (its
//    stage frame shifted), with time constant tau and at most a set rate,
//    so the operator never feels a step;
//  - stiffness and adhesion: the model's repulsive force is scaled by
//    k_est / k_model and its attractive force by A_est / A_model (the
//    model's own curve shape kept; k_model, A_model and its contact line
//    come from a quasi-static sweep of the model at construction, through
//    the same estimator).
// What the operator feels is only as right as the model: where the slave
// meets what the model lacks, the slave's safety acts (and the estimates
// follow within tau plus the delay).
#pragma once

#include <memory>

#include "haptics/link/environment_estimator.hpp"
#include "haptics/link/scheme.hpp"

namespace telenano::link {

// The estimator's settings for a slave (from its force and position resolution).
EstimatorConfig estimator_config(const haptics::SlaveSpecs& specs, double force_limit_N);

// The local model's own contact line and pull-off, by a quasi-static sweep
// to `probe_force_N` and back (telenano::InputError when it never touches).
EnvironmentEstimate sweep_model(const LocalModel& model, const EstimatorConfig& config, double probe_force_N);

class ModelMediatedMaster final : public MasterHalf {
 public:
  ModelMediatedMaster(const SchemeParams& params, const haptics::SlaveSpecs& slave, const LocalModel& model);
  void begin(const SlaveStream& first) noexcept override;
  void step(double z_command_m, double dt_s, MasterStream& out) noexcept override;
  haptics::SlaveSample rendered() const noexcept override;
  haptics::SlaveTruth truth() const noexcept override;

  const EnvironmentEstimate& model_contact() const noexcept { return model_contact_; }
  double surface_shift_m() const noexcept { return shift_m_; }
  double stiffness_scale() const noexcept { return stiffness_scale_; }
  double adhesion_scale() const noexcept { return adhesion_scale_; }

 private:
  SchemeParams params_;
  std::unique_ptr<haptics::NanoSimulatorSlave> model_;
  EnvironmentEstimate model_contact_;
  double model_z0_m_ = 0, slave_z0_m_ = 0, t_s_ = 0;
  double shift_m_ = 0, stiffness_scale_ = 1, adhesion_scale_ = 1;
};

class ModelMediatedSlave final : public SlaveHalf {
 public:
  explicit ModelMediatedSlave(const EstimatorConfig& config) : estimator_(config) {}
  void begin(const haptics::SlaveSample& s) noexcept override { z_command_m_ = z_reference_m_ = s.z_m; }
  void receive(const MasterStream& m) noexcept override { z_command_m_ = m.z_command_m; }
  double step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept override;
  void applied(double z_m) noexcept override { z_reference_m_ = z_m; }
  const EnvironmentEstimator& estimator() const noexcept { return estimator_; }

 private:
  EnvironmentEstimator estimator_;
  double z_command_m_ = 0, z_reference_m_ = 0;
};

}  // namespace telenano::link
