// Choosing the master device: "virtual" (the linear-motor model with a
// simulated operator), "comedi" (the rig; falls back to virtual, saying why,
// when it cannot be opened) or "null".
#pragma once

#include <memory>
#include <string>

#include "haptics/devices/comedi_device.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/master_device.hpp"

namespace telenano::haptics {

struct MasterChoice {
  std::unique_ptr<MasterDevice> device;
  std::string kind;      // what was opened: virtual | comedi | null
  std::string message;   // one line for the user (why a fallback happened), or ""
  bool fell_back = false;
};

// `hand` drives the virtual device (not owned; may be null).
MasterChoice open_master(const std::string& kind, const LinearMotorParams& model, Operator* hand,
                         const ComediMasterConfig& comedi = {});

}  // namespace telenano::haptics
