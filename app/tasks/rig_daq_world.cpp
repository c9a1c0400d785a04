#include "app/tasks/rig_daq_world.hpp"

#include <algorithm>

#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/error.hpp"

namespace telenano::tasks {

using Eigen::Vector3d;

RigDaqWorld::RigDaqWorld(VirtualTaskRig& rig)
    : rig_(rig), reference_m_(stage_rest_m()), gain_2_(rig.config().params.electronics.gain_2) {}

void RigDaqWorld::advance(double dt_s) noexcept { rig_.step(dt_s, reference_m_ - Vector3d(0, 0, kZRest_m)); }

Vector3d RigDaqWorld::stage_rest_m() const noexcept { return rig_.stage_true_m() + Vector3d(0, 0, kZRest_m); }

Vector3d RigDaqWorld::stage_measured_m() const noexcept { return rig_.read().stage_m + Vector3d(0, 0, kZRest_m); }

double RigDaqWorld::deflection_output_V(double offset_V) noexcept {
  // The amplifier is linear up to its rails: the offset input adds G2 V_off.
  const double rail = rig_.saturation_V();
  return std::clamp(rig_.read().deflection_V + gain_2_ * offset_V, -rail, rail);
}

RigDaqStack open_rig_daq(VirtualTaskRig& rig, const haptics::RigConfig& config, std::uint64_t seed) {
  if (config.device != "sim")
    throw InputError(config.origin + ": device " + config.device +
                     ": assemble on a board needs the optical microscope's frames from a camera, which this "
                     "command does not read yet (device sim: the simulated board with the rig's world)");
  RigDaqStack s;
  s.world = std::make_unique<RigDaqWorld>(rig);
  haptics::SimulatedDaqOptions o;
  o.world.seed = seed;
  auto board = std::make_unique<haptics::SimulatedDaq>(*s.world, o);
  s.slave = std::make_unique<haptics::DaqRigSlave>(config, std::move(board));
  return s;
}

}  // namespace telenano::tasks
