// Built when libcomedi-dev is absent: the Comedi backend says so.
#include "haptics/devices/comedi_device.hpp"

namespace telenano::haptics {

bool comedi_backend_compiled() { return false; }

std::unique_ptr<MasterDevice> open_comedi_master(const ComediMasterConfig&, std::string& why_not) {
  why_not = "this telenano was built without the Comedi backend (install libcomedi-dev and rebuild)";
  return nullptr;
}

}  // namespace telenano::haptics
