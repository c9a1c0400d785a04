// The slaves the exercises teleoperate, behind haptics::SlaveDevice so that
// the project's Teleoperator (FRS controller, safety rules) drives them as it
// drives every slave:
//  - ReplaceableSlave: the Nano Simulator's z axis (NanoSimulatorSlave) whose
//    simulator can be exchanged mid-attempt, keeping the stage position the
//    controller sees continuous: a blunted tip (tip_damage.hpp) or the next
//    hidden region of `discriminate` (a sample of other stiffness or
//    adhesion) is a new simulator under the same stage.
//  - PushAxisSlave: the task rig of Sec. 7.5.2 (app/tasks/task_rig.hpp), its
//    stage moved along one push direction by the 1-DOF master: "z" is the
//    travel of the tip over the sample along the push, the force is the
//    deflection force k_c S (V - V_0) the particle puts on the tip. The
//    moves between pushes (lift, move, lower, re-park with T1) are automatic,
//    as in the thesis' task-based interface.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "app/tasks/push_tasks.hpp"
#include "app/tasks/task_rig.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"

namespace telenano::training {

class ReplaceableSlave final : public haptics::SlaveDevice {
 public:
  explicit ReplaceableSlave(std::unique_ptr<haptics::NanoSimulatorSlave> inner);

  const haptics::SlaveSpecs& specs() const override { return specs_; }
  haptics::SlaveSample read() noexcept override;
  void command_z(double z_m) noexcept override { inner_->command_z(z_m - offset_m_); }
  void hold() noexcept override { inner_->hold(); }
  void set_xy(double x_m, double y_m) noexcept override { inner_->set_xy(x_m, y_m); }
  void advance(double t_s, double dt_s) noexcept override { inner_->advance(t_s, dt_s); }
  haptics::SlaveTruth truth() const noexcept override;

  // The new simulator takes over; its stage is offset so that the stage
  // position reported stays where it was.
  void replace(std::unique_ptr<haptics::NanoSimulatorSlave> inner);
  const haptics::NanoSimulatorSlave& inner() const { return *inner_; }

 private:
  void update_specs();
  std::unique_ptr<haptics::NanoSimulatorSlave> inner_;
  haptics::SlaveSpecs specs_;
  double offset_m_ = 0;
};

class PushAxisSlave final : public haptics::SlaveDevice {
 public:
  // Builds the rig with the tip over `tip_start_m` (sample frame), parks it
  // (T1) and takes the free deflection's baseline. InputError / runtime
  // errors when the rig refuses the set or T1 finds no surface.
  PushAxisSlave(const tasks::VirtualRigConfig& config, const tasks::TaskSettings& settings);

  const haptics::SlaveSpecs& specs() const override { return specs_; }
  haptics::SlaveSample read() noexcept override { return sample_; }
  void command_z(double travel_m) noexcept override { travel_ref_m_ = travel_m; }
  void hold() noexcept override { travel_ref_m_ = travel_true_m(); }
  void set_xy(double, double) noexcept override {}
  void advance(double t_s, double dt_s) noexcept override;
  haptics::SlaveTruth truth() const noexcept override;

  // Automatic move (simulated time, returned [s]): lift, carry the stage so
  // that the tip stands `standoff_m` behind particle `index` on the line to
  // `target_m`, lower, re-park; the push axis then points at the target and
  // its travel goes on from `travel_now_m` (what the controller last saw).
  double begin_leg(int index, const Eigen::Vector2d& target_m, double standoff_m, double travel_now_m);
  // The particle's remaining distance to the target along the push [m].
  double remaining_m() const noexcept;
  double distance_to_target_m() const noexcept;   // |particle - target|
  const tasks::VirtualTaskRig& rig() const { return *rig_; }
  int particle() const noexcept { return particle_; }
  double time_s() const noexcept { return rig_->read().time_s; }

 private:
  double travel_true_m() const noexcept;
  Eigen::Vector3d reference_for(double travel_m) const noexcept;
  void read_out() noexcept;
  double run_until_parked(const Eigen::Vector3d& from);

  std::unique_ptr<tasks::VirtualTaskRig> rig_;
  tasks::TaskSettings settings_;
  haptics::SlaveSpecs specs_;
  haptics::SlaveSample sample_;
  double k_c_ = 0, S_ = 0, V0_ = 0;
  Eigen::Vector2d origin_m_{0, 0};     // stage xy at zero travel
  Eigen::Vector2d direction_{1, 0};    // push direction on the sample
  Eigen::Vector2d target_m_{0, 0};
  double park_z_m_ = 0;
  double travel_ref_m_ = 0;
  int particle_ = 0;
};

}  // namespace telenano::training
