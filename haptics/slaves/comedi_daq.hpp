// The Daq on a Comedi board (libcomedi; compiled when libcomedi-dev is
// present, as the master's backend is: haptics/CMakeLists.txt). The board's
// own conversion: its hardware calibration polynomial when it has one
// ("hardware"), the range table ("none"), or a comedi_soft_calibrate file.
#pragma once

#include <memory>
#include <string>

#include "haptics/slaves/daq.hpp"

namespace telenano::haptics {

// Opens `device` (/dev/comedi0). telenano::InputError with one line naming
// the device and why when it cannot (no node, no driver, bad calibration
// file, a build without Comedi).
std::unique_ptr<Daq> open_comedi_daq(const std::string& device, const std::string& calibration);

}  // namespace telenano::haptics
