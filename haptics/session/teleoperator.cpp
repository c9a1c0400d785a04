#include "haptics/session/teleoperator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace telenano::haptics {

double VelocityEstimator::update(double x, double dt_s) noexcept {
  if (!primed_ || !(dt_s > 0)) {
    reset(x);
    return v_;
  }
  const double raw = (x - previous_) / dt_s;
  previous_ = x;
  const double smoothing = dt_s / (dt_s + 1.0 / (2.0 * std::numbers::pi * cutoff_Hz_));
  v_ += smoothing * (raw - v_);
  return v_;
}

Teleoperator::Teleoperator(MasterDevice& master, SlaveDevice& slave, Controller& controller, const TeleopConfig& config)
    : master_(master),
      slave_(slave),
      controller_(controller),
      config_(config),
      safety_(config.safety),
      passivity_(config.safety),
      v_m_estimate_(config.velocity_cutoff_Hz),
      v_s_estimate_(config.velocity_cutoff_Hz),
      v_command_estimate_(config.velocity_cutoff_Hz),
      commands_(std::make_unique<CommandQueue>()),
      snapshots_(std::make_unique<SnapshotBuffer>()) {}

void Teleoperator::apply(const LoopCommand& c) noexcept {
  switch (c.kind) {
    case LoopCommand::Kind::ResetFaults:
      safety_.reset();
      passivity_.reset();
      break;
    case LoopCommand::Kind::SetCursor:
      if (spring_ && std::isfinite(c.a)) spring_->set_cursor(c.a);
      break;
    case LoopCommand::Kind::SetTipXY:
      if (std::isfinite(c.a) && std::isfinite(c.b)) {
        tip_x_ = c.a, tip_y_ = c.b, manual_xy_ = true;
        slave_.set_xy(tip_x_, tip_y_);
      }
      break;
    case LoopCommand::Kind::SetScaling:
      if (c.a > 0 && c.b > 0 && std::isfinite(c.a) && std::isfinite(c.b)) controller_.set_scaling({c.a, c.b});
      break;
    case LoopCommand::Kind::SetPassivityDamping:
      passivity_.set_damping(c.a != 0);
      break;
    case LoopCommand::Kind::Stop:
      break;
  }
}

void Teleoperator::tick(const TickContext& ctx) noexcept {
  for (LoopCommand c; commands_->pop(c);) apply(c);
  safety_.begin_tick();
  if (ctx.watchdog_tripped) safety_.latch(kFaultWatchdog);
  // A simulated device never integrates more than 1000 periods at once.
  const double dt = std::clamp(ctx.dt_s, 0.0, ctx.period_s * 1000.0);

  // Lateral scan (tactile mode), unless the UI has taken over.
  if (scan_.enabled && !manual_xy_) {
    const double u = std::clamp(ctx.t_s, scan_.t_start_s, std::max(scan_.t_start_s, scan_.t_end_s)) - scan_.t_start_s;
    tip_x_ = scan_.x0_m + scan_.vx_m_per_s * u;
    tip_y_ = scan_.y0_m + scan_.vy_m_per_s * u;
    slave_.set_xy(tip_x_, tip_y_);
  }

  // Sensors, relative to where teleoperation started.
  const MasterSample m = master_.read();
  const SlaveSample s = slave_.read();
  if (s.fault) safety_.latch(kFaultSlave);
  if (!started_ && std::isfinite(m.position_m) && std::isfinite(s.z_m)) {
    x_m0_ = m.position_m, z0_ = s.z_m, started_ = true;
    controller_.reset(0.0);
    v_m_estimate_.reset(0.0);
    v_s_estimate_.reset(0.0);
    v_command_estimate_.reset(0.0);
  }
  const double x_m = m.position_m - x_m0_, x_s = s.z_m - z0_;
  const double v_m = v_m_estimate_.update(x_m, dt), v_s = v_s_estimate_.update(x_s, dt);
  const double inputs[] = {m.position_m, m.operator_force_N, s.z_m, s.force_N, s.deflection_V, v_m, v_s};
  const bool inputs_ok = safety_.check_finite(inputs, std::size(inputs));
  if (!inputs_ok) {
    v_m_estimate_.reset(std::isfinite(x_m) ? x_m : 0.0);
    v_s_estimate_.reset(std::isfinite(x_s) ? x_s : 0.0);
  }

  // Controller, with the passivity observer's damping.
  const LinearScaling scaling = controller_.scaling();
  const double F_s_shown = safety_.clip_reflected(s.force_N);
  ControllerOutput out;
  if (inputs_ok) {
    // The slave port's flow is the rate of the stage command: the stage
    // sensor's noise, multiplied by 1/alpha_p, would swamp the observer.
    damping_ = passivity_.update(m.operator_force_N, v_m, s.force_N, v_command_estimate_.value(), scaling.alpha_p, scaling.alpha_f, dt);
    if (passivity_.active()) safety_.event(kFaultPassivityActive);
    ControllerInput in;
    in.dt_s = dt, in.master_x_m = x_m, in.master_v_m_per_s = v_m, in.master_F_N = m.operator_force_N;
    in.slave_x_m = x_s, in.slave_v_m_per_s = v_s, in.slave_F_N = F_s_shown, in.damping_N_s_per_m = damping_;
    out = controller_.step(in);
    const double outputs[] = {out.master_force_N, out.master_position_ref_m, out.slave_command_m};
    safety_.check_finite(outputs, std::size(outputs));
  }

  // Commands: zero force and hold the stage under a latched fault.
  double z_command = s.z_m;
  if (safety_.force_zeroed()) {
    master_.zero_output();
    // Hold where the fault found the stage: once, not from the moving stage
    // every tick (that would keep its momentum and its controller's drive).
    // A hardware slave retreats instead (the simulator's retreat is a hold).
    if (!holding_) slave_.retreat();
    holding_ = true;
    controller_.reset(std::isfinite(x_m) ? x_m : 0.0);
  } else {
    holding_ = false;
    const double max_force = master_.specs().max_force_N;
    if (out.master_position_mode) {
      master_.command_position(x_m0_ + out.master_position_ref_m);
    } else {
      master_.command_force(safety_.saturate_motor(out.master_force_N, max_force));
    }
    const SlaveSpecs& ss = slave_.specs();
    z_command = safety_.limit_slave(z0_ + out.slave_command_m, s.z_m, s.force_N, s.deflection_saturated, ss.k_c_N_per_m);
    if (ss.z_max_m > ss.z_min_m) z_command = std::clamp(z_command, ss.z_min_m, ss.z_max_m);
    slave_.command_z(z_command);
  }
  v_command_estimate_.update(z_command - z0_, dt);

  // Simulated devices advance over the next period.
  master_.advance(ctx.t_s, dt);
  slave_.advance(ctx.t_s, dt);
  // In position mode the device's amplifier is what saturates.
  const double motor = master_.motor_force_N();
  if (out.master_position_mode && master_.specs().max_force_N > 0 &&
      std::abs(motor) >= master_.specs().max_force_N * (1.0 - 1e-9))
    safety_.event(kFaultMotorSaturated);
  safety_.end_tick();

  // Log row and snapshot.
  const SlaveTruth truth = slave_.truth();
  TeleopRecord& r = record_;
  r.t_s = ctx.t_s;
  r.master_x_m = x_m;
  r.master_F_N = m.operator_force_N;
  r.slave_x_m = x_s;
  r.slave_F_N = s.force_N;
  r.alpha_p_master_x_m = scaling.alpha_p * x_m;
  r.alpha_f_slave_F_N = scaling.alpha_f * s.force_N;
  r.master_tau_N = motor;
  r.fault = safety_.tick_faults();
  r.master_x_ref_m = out.master_position_mode ? out.master_position_ref_m : x_m;
  r.gap_m = truth.gap_m;
  r.deflection_V = s.deflection_V;
  r.surface_height_m = truth.surface_height_m;
  r.tip_x_m = tip_x_;
  r.tip_y_m = tip_y_;
  r.compute_s = ctx.stats ? ctx.stats->last_compute_s : 0.0;
  if (!truth_started_) truth_z0_ = truth.stage_z_m, truth_started_ = true;
  r.stage_z_m = truth.stage_z_m - truth_z0_;
  r.contact = truth.contact;
  r.link_delay_s = slave_.link_delay_s();
  if (records_ && !records_->push(r)) ++dropped_records_;

  TeleopSnapshot& snap = snapshots_->back();
  snap.seq = ctx.index + 1;
  snap.t_s = ctx.t_s;
  snap.master_x_m = x_m;
  snap.master_F_N = m.operator_force_N;
  snap.master_tau_N = motor;
  snap.master_x_ref_m = r.master_x_ref_m;
  snap.cursor_m = spring_ ? spring_->cursor_m() : 0.0;
  snap.slave_x_m = x_s;
  snap.z_command_m = z_command;
  snap.slave_F_N = s.force_N;
  snap.deflection_V = s.deflection_V;
  snap.gap_m = truth.gap_m;
  snap.surface_height_m = truth.surface_height_m;
  snap.tip_x_m = tip_x_;
  snap.tip_y_m = tip_y_;
  snap.contact = truth.contact;
  snap.alpha_p = scaling.alpha_p;
  snap.alpha_f = scaling.alpha_f;
  snap.alpha_p_master_x_m = r.alpha_p_master_x_m;
  snap.alpha_f_slave_F_N = r.alpha_f_slave_F_N;
  snap.faults = r.fault;
  snap.latched_faults = safety_.latched();
  snap.passivity_energy_J = passivity_.energy_J();
  snap.passivity_damping_N_s_per_m = damping_;
  if (ctx.stats) snap.loop = *ctx.stats;
  snapshots_->publish();
}

}  // namespace telenano::haptics
