// The tasks' rig (app/tasks/task_rig.hpp) on a real slave
// (haptics/slaves/slave_device.hpp): T1-T3 and the calibrations' stage
// moves go to the slave, which keeps its own safety (slew and range limits,
// the soft z limit, the latched retreat on a fault: docs/rig.md "Safety").
// Frames: the tasks' stage position X (x, y absolute, z from where the task
// rig started) maps to the slave's by a shift fixed when it opens: the slave
// is where it opened when X is `stage_at_open_m`. A slave with a fault
// latched takes no more commands from here (its retreat owns z); faulted()
// says so, and the session stops.
// step() is a loop tick: noexcept, no allocation; on a slave that runs in
// real time (a served rig across the link) it also waits for the tick's
// wall-clock deadline (haptics::ProcedureClock's rule).
#pragma once

#include <Eigen/Core>

#include "app/tasks/task_rig.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::tasks {

class SlaveTaskRig final : public TaskRig {
 public:
  // `noise_pp_V`: the deflection noise the tasks expect (the slave does not
  // report one). Reads the slave once.
  SlaveTaskRig(haptics::SlaveDevice& slave, const Eigen::Vector3d& stage_at_open_m, double noise_pp_V);

  void step(double dt_s, const Eigen::Vector3d& reference_m) noexcept override;
  TaskRigReading read() const noexcept override { return reading_; }
  double scale_m_per_V() const noexcept override { return slave_.specs().S_m_per_V; }
  double saturation_V() const noexcept override { return slave_.specs().deflection_limit_V; }
  double noise_pp_V() const noexcept override { return noise_pp_V_; }

  bool faulted() const noexcept { return last_.fault; }
  // z toward the sample no further than this, in the tasks' frame [m].
  void set_soft_limit(double z_m);
  // A z of the tasks' frame in the slave's.
  double slave_z(double z_m) const noexcept { return z_m - origin_task_m_.z() + origin_slave_m_.z(); }
  haptics::SlaveDevice& slave() noexcept { return slave_; }

 private:
  void take(const haptics::SlaveSample& s) noexcept;

  haptics::SlaveDevice& slave_;
  Eigen::Vector3d origin_task_m_, origin_slave_m_;  // the same point in both frames
  double noise_pp_V_;
  haptics::ProcedureClock clock_;
  haptics::SlaveSample last_;
  TaskRigReading reading_;
  double time_s_ = 0;
};

}  // namespace telenano::tasks
