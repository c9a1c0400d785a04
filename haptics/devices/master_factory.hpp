// Choosing the master device: the virtual one (the linear-motor model with a
// simulated operator), Comedi (the rig; falls back to the virtual one,
// saying why, when it cannot be opened) or the null device.
#pragma once

#include <memory>
#include <string>

#include "haptics/devices/comedi_device.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/master_device.hpp"

namespace telenano::haptics {

enum class MasterKind { virtual_motor, comedi, null };
// "virtual", "comedi", "null": the names files and options use.
const char* master_kind_name(MasterKind kind);
// telenano::InputError for any other name.
MasterKind parse_master_kind(const std::string& name);

struct MasterChoice {
  std::unique_ptr<MasterDevice> device;
  MasterKind kind = MasterKind::virtual_motor;  // what was opened
  std::string message;   // one line for the user (why a fallback happened), or ""
  bool fell_back = false;
};

// `hand` drives the virtual device (not owned; may be null).
MasterChoice open_master(MasterKind kind, const LinearMotorParams& model, Operator* hand,
                         const ComediMasterConfig& comedi = {});

}  // namespace telenano::haptics
