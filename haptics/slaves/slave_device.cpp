#include "haptics/slaves/slave_device.hpp"

#include "physics/core/error.hpp"

namespace telenano::haptics {

const char* slave_fault_name(std::size_t bit_index) {
  static const char* const names[kSlaveFaultKinds] = {"link_lost",  "reply_late", "out_of_order",
                                                      "malformed",  "too_slow",   "non_finite",
                                                      "saturation", "device",     "loop"};
  return bit_index < kSlaveFaultKinds ? names[bit_index] : "?";
}

double SlaveDevice::deflection_burst(double, std::size_t, std::vector<double>&) {
  throw InputError(specs().name + ": this slave cannot record a fast deflection burst");
}

}  // namespace telenano::haptics
