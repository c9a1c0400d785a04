// Built when libcomedi-dev is absent: the Comedi Daq says so.
#include "haptics/slaves/comedi_daq.hpp"

#include "physics/core/error.hpp"

namespace telenano::haptics {

std::unique_ptr<Daq> open_comedi_daq(const std::string& device, const std::string&) {
  throw InputError(device + ": this telenano was built without the Comedi backend (install libcomedi-dev and rebuild)");
}

}  // namespace telenano::haptics
