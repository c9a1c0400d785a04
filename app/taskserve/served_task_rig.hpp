// The task rig served across the link (telenano task-serve, docs/network.md
// "Assembling across the link"): the virtual rig of the assembly pipeline
// (app/tasks/task_rig.hpp: stage, cantilever, substrate, particles and their
// pushing) behind the simulated DAQ board, driven by the thesis DAQ rig
// slave of the server's rig file (app/tasks/rig_daq_world.hpp: its codes,
// slew and range limits, soft limit and latched retreat), as `assemble
// --slave comedi:sim` drives it in one process. The slave server's loop
// drives it like any slave (the master's z and xy through the link's
// safety); the master's world requests (haptics/link/served_world.hpp)
// are answered from the rig as it is when they arrive:
//   {"what": "view"}                      the truth: time, tip, stage, particles
//   {"what": "frame", "roi": [x0, y0, w, h] | null, "seed": "HEX"}
//                                         the OM camera's frame (RGBA bytes)
//   {"what": "afm", "center_m": [x, y], "size_m", "pixels", "mode": "tapping" | "contact",
//    "tip_radius_m", "noise_m", "seed": "HEX"}
//                                         an AFM image (a height map message)
//   {"what": "soft_limit", "contact_z_m"} the soft limit past T1's contact (the rig file's margin added)
// Every answer's header carries "view". The loop's tick and an answer share
// one mutex, which an answer holds only to copy the rig's state (the frame
// and the scan are computed outside it), so the tick waits microseconds at
// most.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>

#include "app/taskserve/task_rig_request.hpp"
#include "app/tasks/rig_daq_world.hpp"
#include "app/tasks/task_rig.hpp"
#include "haptics/link/served_world.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::taskserve {

class ServedTaskRig final : public haptics::SlaveDevice, public link::ServedWorld {
 public:
  // telenano::InputError for a request or rig file it cannot serve.
  ServedTaskRig(const TaskRigRequest& request, const haptics::RigConfig& rig_file);
  ~ServedTaskRig() override;

  const haptics::SlaveSpecs& specs() const override { return slave().specs(); }
  haptics::SlaveSample read() noexcept override;
  void command_z(double z_m) noexcept override { slave().command_z(z_m); }
  void hold() noexcept override { slave().hold(); }
  void set_xy(double x_m, double y_m) noexcept override { slave().set_xy(x_m, y_m); }
  void advance(double t_s, double dt_s) noexcept override;
  haptics::SlaveTruth truth() const noexcept override { return slave().truth(); }
  void retreat() noexcept override { slave().retreat(); }
  haptics::SlaveSample measure() override;
  void set_soft_limit(double z_max_m) override { slave().set_soft_limit(z_max_m); }
  haptics::SlaveStatus status() const override { return slave().status(); }
  void close() override { slave().close(); }

  std::string answer(const json::Value& request) override;

 private:
  haptics::DaqRigSlave& slave() const { return *daq_.slave; }
  json::Value view_json();  // under the lock

  TaskRigRequest request_;
  haptics::RigConfig rig_file_;
  std::unique_ptr<tasks::VirtualTaskRig> rig_;
  tasks::RigDaqStack daq_;
  std::mutex mutex_;                        // the rig's state: the loop's tick vs an answer
  std::atomic<double> pending_soft_limit_;  // NaN: none (an answer sets it, the tick applies it)
};

}  // namespace telenano::taskserve
