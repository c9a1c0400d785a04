// The master-device interface generalised to N degrees of freedom (issue 17,
// "A 3-DOF master"; thesis Ch. 8: "haptic device degree of freedom should be
// increased to three"). Each axis is what a 1-DOF master is
// (master_device.hpp: specs in SI, quantised sensors, a torque or a position
// command, saturation); the 1-DOF arm is the N = 1 case and stays as it is.
//
// Axes and signs of the 3-DOF device: 0 = x, 1 = y (the sample plane, as the
// sample's axes), 2 = z toward the sample (the 1-DOF arm's axis: x_m > 0
// commands the tip down). On every axis a positive operator or motor force
// pushes the arm toward +axis.
//
// Everything a loop tick calls is noexcept and allocates nothing.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/master_device.hpp"

namespace telenano::haptics {

inline constexpr std::size_t kMaxMasterAxes = 6;

class MultiAxisMaster {
 public:
  virtual ~MultiAxisMaster() = default;
  virtual std::size_t dof() const noexcept = 0;
  virtual const MasterSpecs& specs(std::size_t axis) const noexcept = 0;
  // Per axis, as MasterDevice's calls (axis < dof()).
  virtual MasterSample read(std::size_t axis) noexcept = 0;
  virtual void command_force(std::size_t axis, double force_N) noexcept = 0;
  virtual void command_position(std::size_t axis, double x_ref_m) noexcept = 0;
  virtual double motor_force_N(std::size_t axis) const noexcept = 0;
  // Every axis at once.
  virtual void zero_output() noexcept = 0;
  virtual void advance(double t_s, double dt_s) noexcept = 0;
};

// N independent 1-DOF devices as one N-DOF master (not owned): the 1-DOF
// arm alone (N = 1), or one linear-motor arm per axis.
class AxesMaster final : public MultiAxisMaster {
 public:
  // InputError for no axis, more than kMaxMasterAxes or a null device.
  explicit AxesMaster(std::vector<MasterDevice*> axes);
  std::size_t dof() const noexcept override { return axes_.size(); }
  const MasterSpecs& specs(std::size_t axis) const noexcept override { return axes_[axis]->specs(); }
  MasterSample read(std::size_t axis) noexcept override { return axes_[axis]->read(); }
  void command_force(std::size_t axis, double force_N) noexcept override { axes_[axis]->command_force(force_N); }
  void command_position(std::size_t axis, double x_ref_m) noexcept override { axes_[axis]->command_position(x_ref_m); }
  double motor_force_N(std::size_t axis) const noexcept override { return axes_[axis]->motor_force_N(); }
  void zero_output() noexcept override;
  void advance(double t_s, double dt_s) noexcept override;

 private:
  std::vector<MasterDevice*> axes_;
};

// The virtual 3-DOF device: three linear-motor arms of Sec. 4.2 (Eq. 4.4,
// 4.5, 5.7: mass, damping, the +-10 V amplifier's force saturation, the
// 0.004 cm and 0.1 N sensor steps, end stops), one per axis, each with its
// own operator hand (scripted, a spring to a mouse/keyboard cursor, or
// none). The same model as the 1-DOF virtual device, axis by axis:
// a stage-like gimbal coupling between the axes is not modelled.
class Virtual3DofMaster {
 public:
  // `hands` may hold nulls (no operator on that axis); not owned.
  Virtual3DofMaster(const std::array<LinearMotorParams, 3>& axes, const std::array<Operator*, 3>& hands);
  MultiAxisMaster& device() noexcept { return *device_; }
  void set_operator(std::size_t axis, Operator* hand) noexcept { arms_[axis]->set_operator(hand); }
  const VirtualMasterDevice& arm(std::size_t axis) const noexcept { return *arms_[axis]; }

 private:
  std::array<std::unique_ptr<VirtualMasterDevice>, 3> arms_;
  std::unique_ptr<AxesMaster> device_;
};

}  // namespace telenano::haptics
