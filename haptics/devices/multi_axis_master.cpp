#include "haptics/devices/multi_axis_master.hpp"

#include "physics/core/error.hpp"

namespace telenano::haptics {

AxesMaster::AxesMaster(std::vector<MasterDevice*> axes) : axes_(std::move(axes)) {
  if (axes_.empty() || axes_.size() > kMaxMasterAxes)
    throw InputError("master: an N-DOF master needs 1 to " + std::to_string(kMaxMasterAxes) + " axes");
  for (const MasterDevice* a : axes_)
    if (!a) throw InputError("master: an axis has no device");
}

void AxesMaster::zero_output() noexcept {
  for (MasterDevice* a : axes_) a->zero_output();
}

void AxesMaster::advance(double t_s, double dt_s) noexcept {
  for (MasterDevice* a : axes_) a->advance(t_s, dt_s);
}

Virtual3DofMaster::Virtual3DofMaster(const std::array<LinearMotorParams, 3>& axes, const std::array<Operator*, 3>& hands) {
  std::vector<MasterDevice*> devices;
  for (std::size_t k = 0; k < 3; ++k) {
    arms_[k] = std::make_unique<VirtualMasterDevice>(axes[k], hands[k]);
    devices.push_back(arms_[k].get());
  }
  device_ = std::make_unique<AxesMaster>(std::move(devices));
}

}  // namespace telenano::haptics
