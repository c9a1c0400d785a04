#include "haptics/session/teleop_session.hpp"

#include "haptics/devices/master_factory.hpp"

namespace telenano::haptics {

TeleopSession::TeleopSession(const physics::Params& params, const SessionConfig& c)
    : hand_(std::make_unique<SpringOperator>(c.spring_N_per_m, c.spring_damping_N_s_per_m, c.spring_max_force_N)) {
  MasterChoice choice = open_master(c.master_kind, c.master, hand_.get(), c.comedi);
  master_ = std::move(choice.device);
  master_kind_ = choice.kind;
  device_message_ = choice.message;
  if (c.device) {
    slave_ = c.device;
  } else {
    own_slave_ = std::make_unique<NanoSimulatorSlave>(params, c.slave);
    slave_ = own_slave_.get();
  }
  if (c.device && c.approach) {
    ProcedureClock clock(*slave_, 1.0 / c.loop.rate_hz);
    clock.set_stop_flag(c.approach_stop);
    clock.set_time_out(c.approach_time_s);
    approach_ = approach_surface(*slave_, clock, *c.approach, c.limits, c.slave.initial_gap_m, c.slave.preload_N);
  }
  if (c.controller == ControllerKind::VirtualImpedance)
    controller_ = std::make_unique<VirtualImpedanceController>(c.vi, c.scaling);
  else
    controller_ = std::make_unique<ForceReflectingServoController>(c.frs, c.scaling);
  teleop_ = std::make_unique<Teleoperator>(*master_, *slave_, *controller_, c.teleop);
  teleop_->set_spring_operator(hand_.get());
  if (c.attach) c.attach(*teleop_);
  loop_ = std::make_unique<FixedRateLoop>(*teleop_, c.loop);
}

// Once, just before the first tick (a model-mediated slave aligns its model).
void TeleopSession::begin() {
  if (!begun_) slave_->begin_loop(), begun_ = true;
}

void TeleopSession::start() {
  begin();
  loop_->start();
}

TeleopSession::~TeleopSession() {
  if (loop_) loop_->stop();
}

}  // namespace telenano::haptics
