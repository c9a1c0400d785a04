// Test doubles for the haptics tests: simple plants whose steady states the
// thesis' closed forms assume (Sec. 5.4: "master and slave follow their
// commands", a spring sample F_s = K x_s). Not contact models.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "haptics/devices/master_device.hpp"
#include "haptics/slaves/slave_device.hpp"

namespace telenano::haptics::testing {

// Follows its command through a first-order lag of time constant tau_s:
// position mode -> the reference; force mode -> compliance * force (x = c tau_m).
class LagMaster final : public MasterDevice {
 public:
  LagMaster(double tau_s, double compliance_m_per_N, double F_op_N) : tau_(tau_s), c_(compliance_m_per_N), F_op_(F_op_N) {
    specs_.name = "lag master";
    specs_.min_position_m = -1e3;
    specs_.max_position_m = 1e3;
    specs_.max_force_N = 1e9;
  }
  const MasterSpecs& specs() const override { return specs_; }
  MasterSample read() noexcept override { return {x_, F_op_}; }
  void command_force(double f) noexcept override { target_ = c_ * f, force_ = f; }
  void command_position(double x) noexcept override { target_ = x; }
  void zero_output() noexcept override { force_ = 0; }
  void advance(double, double dt) noexcept override { x_ += std::min(1.0, dt / tau_) * (target_ - x_); }
  double motor_force_N() const noexcept override { return force_; }
  void set_operator_force(double f) { F_op_ = f; }
  double x() const { return x_; }

 private:
  MasterSpecs specs_;
  double tau_, c_, F_op_, x_ = 0, target_ = 0, force_ = 0;
};

// A stage that follows its command through a first-order lag, pressing a
// cantilever (deflection sensitivity S, stiffness k_c) onto a spring sample
// of stiffness K_sample beyond z_wall: F_s = k_eff (z - z_wall)+, with
// k_eff = k_c K / (k_c + K) (Eq. 5.10); the deflection saturates at +-10 V.
class SpringSlave final : public SlaveDevice {
 public:
  SpringSlave(double tau_s, double k_c, double K_sample, double z_wall_m) : tau_(tau_s), k_c_(k_c), K_(K_sample), wall_(z_wall_m) {
    specs_.name = "spring slave";
    specs_.z_min_m = -1;
    specs_.z_max_m = 1;
    specs_.k_c_N_per_m = k_c;
    specs_.S_m_per_V = 33e-9;
    specs_.deflection_limit_V = 10;
  }
  const SlaveSpecs& specs() const override { return specs_; }
  SlaveSample read() noexcept override {
    SlaveSample s;
    s.z_m = z_;
    const double k_eff = K_ > 0 ? k_c_ * K_ / (k_c_ + K_) : k_c_;
    const double F = k_eff * std::max(0.0, z_ - wall_);
    const double volts = F / (k_c_ * specs_.S_m_per_V);
    s.deflection_V = std::clamp(volts, -10.0, 10.0);
    s.deflection_saturated = std::abs(volts) >= 10.0;
    s.force_N = s.deflection_V * k_c_ * specs_.S_m_per_V;
    if (poison_) s.force_N = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  void command_z(double z) noexcept override { target_ = z, last_command_ = z; }
  void hold() noexcept override { target_ = z_, held_ = true; }
  void set_xy(double, double) noexcept override {}
  void advance(double, double dt) noexcept override { z_ += std::min(1.0, dt / tau_) * (target_ - z_); }
  double z() const { return z_; }
  double last_command() const { return last_command_; }
  bool held() const { return held_; }
  void poison(bool on) { poison_ = on; }

 private:
  SlaveSpecs specs_;
  double tau_, k_c_, K_, wall_, z_ = 0, target_ = 0, last_command_ = 0;
  bool held_ = false, poison_ = false;
};

}  // namespace telenano::haptics::testing
