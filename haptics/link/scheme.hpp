// The two halves of a delay-robust scheme (docs/network.md "Schemes"): the
// master half sits between the controller (VI or FRS, unchanged) and the
// link, the slave half between the link and the slave device. The
// controller keeps its port: it commands the slave's z and reads a slave
// sample; what it reads and what reaches the stage is the scheme's.
//
//   none            z command across, the measured sample back (delayed)
//   wave            wave variables, wave.hpp
//   tdpa            time-domain passivity observers and controllers, tdpa.hpp
//   model-mediated  a local Nano Simulator with estimated parameters, model_mediated.hpp
//
// Everything crosses in slave units; the scaling of SchemeParams is the
// session's (Eq. 5.11), so alpha_p and alpha_f act exactly as without the
// link. step() functions run inside loop ticks: noexcept, no allocation.
#pragma once

#include <memory>

#include "haptics/link/link_types.hpp"
#include "haptics/link/wire.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/params/params.hpp"

namespace telenano::link {

// The master half.
class MasterHalf {
 public:
  explicit MasterHalf(const haptics::SlaveSpecs& slave) : k_c_(slave.k_c_N_per_m), S_m_per_V_(slave.S_m_per_V) {}
  virtual ~MasterHalf() = default;
  // The session starts: the slave's first stream (where it is, what it feels).
  virtual void begin(const SlaveStream& first) noexcept { last_ = first; }
  // A fresh datagram from the slave.
  virtual void receive(const SlaveStream& s) noexcept { last_ = s; }
  // One master tick: the controller's slave command (absolute, slave frame)
  // after its safety; fills the scheme's fields of the outgoing stream.
  virtual void step(double z_command_m, double dt_s, MasterStream& out) noexcept = 0;
  // What the controller reads next (force, deflection, z).
  virtual haptics::SlaveSample rendered() const noexcept = 0;
  // What is known of the slave's truth (model-mediated: the local model's).
  virtual haptics::SlaveTruth truth() const noexcept;
  const SlaveStream& last() const noexcept { return last_; }

 protected:
  // The newest stream as a sample, with `force_N` in place of the measured force.
  haptics::SlaveSample sample_with_force(double force_N) const noexcept;
  SlaveStream last_;
  double k_c_ = 0, S_m_per_V_ = 0;  // to turn a force into the deflection it means
};

// The slave half.
class SlaveHalf {
 public:
  virtual ~SlaveHalf() = default;
  // The session starts with the slave where it is.
  virtual void begin(const haptics::SlaveSample& s) noexcept = 0;
  // A fresh datagram from the master.
  virtual void receive(const MasterStream& m) noexcept = 0;
  // One slave tick: the z reference the scheme asks for (before the slave's
  // safety); fills the scheme's fields of the outgoing stream.
  virtual double step(const haptics::SlaveSample& measured, double dt_s, SlaveStream& out) noexcept = 0;
  // The reference the slave's safety let through this tick.
  virtual void applied(double z_m) noexcept { (void)z_m; }
};

// The local model of model-mediated teleoperation: the Nano Simulator of
// the session's parameter set and options (the scenario's gap).
struct LocalModel {
  const physics::Params* params = nullptr;
  haptics::NanoSimulatorOptions options;
  // The force the session works at (the sweep that measures the model's
  // contact goes to it) [N]; 0: a quarter of the slave's force range.
  double probe_force_N = 0;
};

// `model` is required for model-mediated (telenano::InputError otherwise).
std::unique_ptr<MasterHalf> make_master_half(const SchemeParams& params, const haptics::SlaveSpecs& slave,
                                             const LocalModel* model);
// `specs` are the slave's (force resolution and limit for the estimator).
std::unique_ptr<SlaveHalf> make_slave_half(const SchemeParams& params, const haptics::SlaveSpecs& specs,
                                           double force_limit_N);

}  // namespace telenano::link
