// The task rig's world (app/tasks/task_rig.hpp: the stage, the cantilever,
// the substrate and the particles with their pushing model) behind the
// simulated DAQ board's connectors (haptics/slaves/daq_analog_world.hpp), so
// that `telenano assemble --slave comedi:sim` drives it through the thesis
// rig slave (haptics/slaves/daq_rig_slave.hpp): its D/A codes, the A/D's
// codes, noise and 10 us conversions, the slave's slew limits, soft range,
// soft limit and latched retreat. The world keeps its own physics (the
// stage's PI loop and LVDT noise, the cantilever against the substrate and
// the particles, the bridge amplifier's noise and saturation, Eq. 3.2).
// Wiring (thesis Ch. 3, assets/rigs/thesis-daq-sim.json): the controller
// inputs and LVDT monitors are stage coordinates; the task rig's z = 0 (its
// start, 4 um above the substrate) sits at the middle of the z travel, so
// the stage has room to retract.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "app/tasks/task_rig.hpp"
#include "haptics/slaves/daq_analog_world.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/rig_file.hpp"

namespace telenano::tasks {

class RigDaqWorld final : public haptics::DaqAnalogWorld {
 public:
  static constexpr double kZRest_m = 50e-6;  // the task rig's z = 0 in stage coordinates
  explicit RigDaqWorld(VirtualTaskRig& rig);

  void command_stage(const Eigen::Vector3d& reference_m) noexcept override { reference_m_ = reference_m; }
  void advance(double dt_s) noexcept override;
  Eigen::Vector3d stage_rest_m() const noexcept override;
  Eigen::Vector3d stage_measured_m() const noexcept override;
  double deflection_output_V(double offset_V) noexcept override;

 private:
  VirtualTaskRig& rig_;
  Eigen::Vector3d reference_m_;
  double gain_2_;
};

// The thesis DAQ rig slave of `config` (device sim) on the simulated board
// (its noise from `seed`) whose analog world is `rig`: what assemble
// --slave comedi:... drives in process, and what task-serve serves.
// telenano::InputError for a rig file of another device.
struct RigDaqStack {
  std::unique_ptr<RigDaqWorld> world;
  std::unique_ptr<haptics::DaqRigSlave> slave;
};
RigDaqStack open_rig_daq(VirtualTaskRig& rig, const haptics::RigConfig& config, std::uint64_t seed);

}  // namespace telenano::tasks
