// The null master: no travel, no force, reads zeros and ignores commands, so
// that a loop (and the app) always has a device (CHAI3D's habit).
#pragma once

#include "haptics/devices/master_device.hpp"

namespace telenano::haptics {

class NullMasterDevice final : public MasterDevice {
 public:
  NullMasterDevice() {
    specs_.name = "null";
    specs_.simulated = true;
  }
  const MasterSpecs& specs() const override { return specs_; }
  MasterSample read() noexcept override { return {}; }
  void command_force(double) noexcept override {}
  void command_position(double) noexcept override {}
  void zero_output() noexcept override {}
  void advance(double, double) noexcept override {}
  double motor_force_N() const noexcept override { return 0.0; }

 private:
  MasterSpecs specs_;
};

}  // namespace telenano::haptics
