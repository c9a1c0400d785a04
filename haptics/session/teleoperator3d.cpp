#include "haptics/session/teleoperator3d.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::haptics {

Teleoperator3d::Teleoperator3d(MultiAxisMaster& master, Push3dSlave& slave, AxesController& controller,
                               const TeleopConfig& config)
    : master_(master),
      slave_(slave),
      controller_(controller),
      config_(config),
      safety_(config.safety),
      v_m_{VelocityEstimator(config.velocity_cutoff_Hz), VelocityEstimator(config.velocity_cutoff_Hz),
           VelocityEstimator(config.velocity_cutoff_Hz)},
      v_s_{VelocityEstimator(config.velocity_cutoff_Hz), VelocityEstimator(config.velocity_cutoff_Hz),
           VelocityEstimator(config.velocity_cutoff_Hz)},
      commands_(std::make_unique<Teleop3dCommandQueue>()),
      snapshots_(std::make_unique<Teleop3dSnapshotBuffer>()) {
  if (master.dof() != 3 || controller.dof() != 3) throw InputError("3-DOF teleoperation: master and controller need 3 axes");
}

void Teleoperator3d::tick(const TickContext& ctx) noexcept {
  for (Teleop3dCommand c; commands_->pop(c);) {
    if (c.kind == Teleop3dCommand::Kind::ResetFaults) safety_.reset();
    if (c.kind == Teleop3dCommand::Kind::SetCursor && c.axis < 3 && springs_[c.axis] && std::isfinite(c.value))
      springs_[c.axis]->set_cursor(c.value);
  }
  safety_.begin_tick();
  if (ctx.watchdog_tripped) safety_.latch(kFaultWatchdog);
  const double dt = std::clamp(ctx.dt_s, 0.0, ctx.period_s * 1000.0);

  // Sensors, relative to where teleoperation started.
  std::array<MasterSample, 3> m;
  for (std::size_t k = 0; k < 3; ++k) m[k] = master_.read(k);
  const Push3dReading s = slave_.read();  // a copy: the tick logs what it read, before the slave advances
  if (!started_) {
    for (std::size_t k = 0; k < 3; ++k) {
      x_m0_[k] = m[k].position_m, x_s0_[k] = s.position_m[k];
      controller_.reset(k, 0.0);
      v_m_[k].reset(0.0), v_s_[k].reset(0.0);
    }
    started_ = true;
  }
  std::array<double, 3> x_m{}, x_s{}, v_m{}, v_s{};
  for (std::size_t k = 0; k < 3; ++k) {
    x_m[k] = m[k].position_m - x_m0_[k], x_s[k] = s.position_m[k] - x_s0_[k];
    v_m[k] = v_m_[k].update(x_m[k], dt), v_s[k] = v_s_[k].update(x_s[k], dt);
    const double inputs[] = {x_m[k], m[k].operator_force_N, x_s[k], s.force_N[k], v_m[k], v_s[k]};
    if (!safety_.check_finite(inputs, std::size(inputs))) v_m_[k].reset(0.0), v_s_[k].reset(0.0);
  }
  if (s.saturated) safety_.event(kFaultDeflectionSaturated);

  // Controllers, axis by axis.
  std::array<ControllerOutput, 3> out{};
  if (!safety_.force_zeroed()) {
    for (std::size_t k = 0; k < 3; ++k) {
      ControllerInput in;
      in.dt_s = dt, in.master_x_m = x_m[k], in.master_v_m_per_s = v_m[k], in.master_F_N = m[k].operator_force_N;
      in.slave_x_m = x_s[k], in.slave_v_m_per_s = v_s[k];
      in.slave_F_N = k == 2 ? safety_.clip_reflected(s.force_N[k]) : s.force_N[k];
      out[k] = controller_.step(k, in);
      const double outputs[] = {out[k].master_force_N, out[k].master_position_ref_m, out[k].slave_command_m};
      safety_.check_finite(outputs, std::size(outputs));
    }
  }

  // Commands: zero force and hold the slave under a latched fault.
  std::array<double, 3> reference{};
  if (safety_.force_zeroed()) {
    master_.zero_output();
    if (!holding_)
      for (std::size_t k = 0; k < 3; ++k) hold_[k] = s.position_m[k];
    holding_ = true;
    reference = hold_;
    for (std::size_t k = 0; k < 3; ++k) controller_.reset(k, x_m[k]);
  } else {
    holding_ = false;
    for (std::size_t k = 0; k < 3; ++k) {
      if (out[k].master_position_mode)
        master_.command_position(k, x_m0_[k] + out[k].master_position_ref_m);
      else
        master_.command_force(k, safety_.saturate_motor(out[k].master_force_N, master_.specs(k).max_force_N));
      reference[k] = x_s0_[k] + out[k].slave_command_m;
    }
    reference[2] = safety_.limit_slave(reference[2], s.position_m[2], s.force_N[2], s.saturated, slave_.k_c_N_per_m());
  }
  slave_.command(reference);
  master_.advance(ctx.t_s, dt);
  slave_.advance(dt);
  for (std::size_t k = 0; k < 3; ++k) {
    const double max = master_.specs(k).max_force_N;
    if (out[k].master_position_mode && max > 0 && std::abs(master_.motor_force_N(k)) >= max * (1.0 - 1e-9))
      safety_.event(kFaultMotorSaturated);
  }
  safety_.end_tick();

  // Log row and snapshot.
  const Push3dTruth& truth = slave_.truth();
  Teleop3dRecord& r = record_;
  r.t_s = ctx.t_s;
  for (std::size_t k = 0; k < 3; ++k) {
    r.master_x_m[k] = x_m[k], r.master_F_N[k] = m[k].operator_force_N, r.master_tau_N[k] = master_.motor_force_N(k);
    r.slave_x_m[k] = x_s[k], r.slave_F_N[k] = s.force_N[k];
  }
  r.normal_V = s.normal_V, r.lateral_V = s.lateral_V;
  r.zeta_lateral_m = truth.zeta_lateral_m;
  r.tip_height_m = truth.tip_height_m;
  r.tip_x_m = truth.tip_m.x(), r.tip_y_m = truth.tip_m.y();
  r.particle_x_m = truth.particle_m.x(), r.particle_y_m = truth.particle_m.y();
  r.particle_angle_rad = truth.push.theta_rad;
  r.substrate_contact = truth.substrate_contact, r.particle_contact = truth.particle_contact;
  r.particle_sliding = truth.particle_contact && truth.push.substrate_slipping;
  r.particle_rolling = truth.particle_contact && truth.push.rolling_slipping;
  r.compute_s = ctx.stats ? ctx.stats->last_compute_s : 0.0;
  r.fault = safety_.tick_faults();
  if (records_ && !records_->push(r)) ++dropped_records_;

  Teleop3dSnapshot& snap = snapshots_->back();
  snap.seq = ctx.index + 1;
  snap.record = r;
  for (std::size_t k = 0; k < 3; ++k) {
    snap.alpha_p[k] = controller_.scaling(k).alpha_p, snap.alpha_f[k] = controller_.scaling(k).alpha_f;
    snap.cursor_m[k] = springs_[k] ? springs_[k]->cursor_m() : 0.0;
  }
  snap.particle_radius_m = slave_.model().particle_radius_m;
  snap.tip_radius_m = slave_.model().tip_radius_m;
  snap.latched_faults = safety_.latched();
  if (ctx.stats) snap.loop = *ctx.stats;
  snapshots_->publish();
}

}  // namespace telenano::haptics
