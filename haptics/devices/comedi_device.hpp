// The real linear-motor master on the rig, through a Comedi DAQ board: the
// arm position and the operator force come in through A/D channels, the
// motor voltage goes out through a D/A channel (thesis Fig. 6.15). Which
// subdevice, channel, range and reference each signal uses, its conversion to
// SI, and the board calibration are parameters (assets/params/haptics/master-comedi.json).
//
// The backend is compiled only when libcomedi-dev is present
// (TELENANO_HAVE_COMEDI); without it, or without a /dev/comedi* node, opening
// fails with a reason and the caller falls back to the virtual device.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/master_device.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

struct ComediChannelConfig {
  int subdevice = 0;
  int channel = 0;
  int range = 0;               // the board's range index
  std::string aref = "ground"; // ground | common | diff | other
  double si_per_V = 1;         // A/D: SI value per volt; D/A: volts per SI value
  double offset = 0;           // added after the gain (SI for A/D, V for D/A)
};

struct ComediMasterConfig {
  std::string device = "/dev/comedi0";
  // "hardware": the board's own (or range-table) conversion; "none": the
  // range table only; otherwise the path of a comedi_soft_calibrate file.
  std::string calibration = "hardware";
  ComediChannelConfig position{0, 0, 0, "ground", 1e-3, 0};      // m per V
  ComediChannelConfig force{0, 1, 0, "ground", 1.8, 0};          // N per V
  ComediChannelConfig motor{1, 0, 0, "ground", 1.0 / 1.8, 0};    // V per N
  LinearMotorParams arm;  // travel, sensor steps, G, K_e, amplifier limit (specs)
};

ComediMasterConfig comedi_config_from_json(const json::Value& object, const std::string& source);
ComediMasterConfig read_comedi_config(const std::string& path);

// True when this build has the Comedi backend.
bool comedi_backend_compiled();
// The /dev/comedi* nodes present on this machine.
std::vector<std::string> comedi_device_nodes();
// Opens the board; nullptr with `why_not` set (one line) when it cannot.
std::unique_ptr<MasterDevice> open_comedi_master(const ComediMasterConfig& config, std::string& why_not);

}  // namespace telenano::haptics
