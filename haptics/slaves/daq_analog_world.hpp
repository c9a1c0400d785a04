// What stands behind the simulated board's connectors (haptics/slaves/
// simulated_daq.hpp): the analog rig of thesis Ch. 3 seen as voltages' sources
// and sinks. The board writes the stage controller's position inputs and
// reads the LVDT monitors and the bridge amplifier's output; between
// conversions the world moves on. The board's own default world is the Nano
// Simulator's z axis (a flat or mapped sample); a caller with a richer world
// (the task rig's particles and pushing model, app/tasks/rig_daq_world.hpp)
// puts it behind the same board, so that the rig slave (daq_rig_slave.hpp)
// drives it through real volts, codes and conversion times.
// All of it runs inside the loop tick: noexcept, no allocation.
#pragma once

#include <Eigen/Core>

namespace telenano::haptics {

class DaqAnalogWorld {
 public:
  virtual ~DaqAnalogWorld() = default;
  // The stage controller's closed-loop position inputs, stage coordinates
  // (each axis 0..travel, z toward the sample) [m].
  virtual void command_stage(const Eigen::Vector3d& reference_m) noexcept = 0;
  // Let dt pass (the stage's loop, the cantilever, the sample).
  virtual void advance(double dt_s) noexcept = 0;
  // Where the stage rests at power-on (the board's first references) [m].
  virtual Eigen::Vector3d stage_rest_m() const noexcept = 0;
  // The LVDT monitors, stage coordinates, with the sensors' noise [m].
  virtual Eigen::Vector3d stage_measured_m() const noexcept = 0;
  // The bridge amplifier's output [V] with `offset_V` at its offset input
  // (Eq. 3.2: V = G2 (G1 V_out + V_off)), its noise and saturation included.
  virtual double deflection_output_V(double offset_V) noexcept = 0;
};

}  // namespace telenano::haptics
