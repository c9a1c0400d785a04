#include "haptics/devices/master_factory.hpp"

#include "haptics/devices/null_device.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

const char* master_kind_name(MasterKind kind) {
  switch (kind) {
    case MasterKind::comedi: return "comedi";
    case MasterKind::null: return "null";
    case MasterKind::virtual_motor: break;
  }
  return "virtual";
}

MasterKind parse_master_kind(const std::string& name) {
  for (MasterKind k : {MasterKind::virtual_motor, MasterKind::comedi, MasterKind::null})
    if (name == master_kind_name(k)) return k;
  throw InputError("unknown master device '" + name + "' (expected virtual, comedi or null)");
}

MasterChoice open_master(MasterKind kind, const LinearMotorParams& model, Operator* hand,
                         const ComediMasterConfig& comedi) {
  MasterChoice choice;
  if (kind == MasterKind::null) {
    choice.device = std::make_unique<NullMasterDevice>();
    choice.kind = MasterKind::null;
    return choice;
  }
  if (kind == MasterKind::comedi) {
    std::string why_not;
    choice.device = open_comedi_master(comedi, why_not);
    if (choice.device) {
      choice.kind = MasterKind::comedi;
      return choice;
    }
    choice.message = "comedi master unavailable: " + why_not + "; using the virtual device instead";
    choice.fell_back = true;
  }
  choice.device = std::make_unique<VirtualMasterDevice>(model, hand);
  choice.kind = MasterKind::virtual_motor;
  return choice;
}

}  // namespace telenano::haptics
