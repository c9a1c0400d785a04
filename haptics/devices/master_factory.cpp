#include "haptics/devices/master_factory.hpp"

#include "haptics/devices/null_device.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

MasterChoice open_master(const std::string& kind, const LinearMotorParams& model, Operator* hand,
                         const ComediMasterConfig& comedi) {
  MasterChoice choice;
  if (kind == "null") {
    choice.device = std::make_unique<NullMasterDevice>();
    choice.kind = "null";
    return choice;
  }
  if (kind == "comedi") {
    std::string why_not;
    choice.device = open_comedi_master(comedi, why_not);
    if (choice.device) {
      choice.kind = "comedi";
      return choice;
    }
    choice.message = "comedi master unavailable: " + why_not + "; using the virtual device instead";
    choice.fell_back = true;
  } else if (kind != "virtual") {
    throw InputError("unknown master device '" + kind + "' (expected virtual, comedi or null)");
  }
  choice.device = std::make_unique<VirtualMasterDevice>(model, hand);
  choice.kind = "virtual";
  return choice;
}

}  // namespace telenano::haptics
