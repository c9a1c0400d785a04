#include "haptics/session/push3d_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "haptics/loop/fixed_rate_loop.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The operator's last hold: from the last knot that starts a constant
// stretch to the end.
double last_hold_start(const std::vector<std::array<double, 2>>& knots) {
  std::size_t i = knots.size() - 1;
  while (i > 0 && knots[i - 1][1] == knots.back()[1]) --i;
  return knots[i][0];
}

std::unique_ptr<ScriptedOperator> make_hand(const std::vector<std::array<double, 2>>& knots) {
  std::vector<double> t, F;
  for (const auto& k : knots) t.push_back(k[0]), F.push_back(k[1]);
  return std::make_unique<ScriptedOperator>(std::move(t), std::move(F));
}

}  // namespace

Push3dSetup push3d_setup() {
  Push3dSetup s;
  // Sec. 7.5.4's set (R_a = 1 um, R_t = 30 nm, k_c and the electronics of
  // the pushing experiments), with an ideal z stage as touch-mica has it.
  s.preset = "thesis-7.5.4";
  s.preset_overrides =
      "stage_control=open-loop,stage_open_loop_resolution_m=0,stage_drift_m_per_s=0,"
      "stage_hysteresis_open_loop_fraction=0,stage_creep_per_decade=0,deflection_noise_pp_V=0.005";
  s.notes.push_back("an ideal z stage (Eq. 5.8 dynamics only) and an ideal lateral stage: at alpha_f = 1e7 the "
                    "closed-loop stage's 20 nm LVDT noise would be several N on the finger (docs/haptics.md)");
  s.notes.push_back("5 mV deflection noise, not 50 mV: through the stiff lateral direction (F = K u) 50 mV is about "
                    "0.5 uN of in-plane noise, which saturates the motors at K_f = 10 (docs/haptics.md)");
  s.notes.push_back("the in-plane force is F = K u from the torsional signal, zeta_z and the model's zeta_y (a quadrant "
                    "detector reads bending and torsion only); no tip-substrate friction while the tip slides");
  s.controller = ControllerKind::ForceReflectingServo;
  // 10 mm of master travel: 2 um in the plane, 200 nm in z.
  s.alpha_p = {2e-4, 2e-4, 2e-5};
  // The same force scale on every axis: the range rule (torsional_alpha_f)
  // gives about 5e4 in the plane, where an 80 nN push is 4 mN on the
  // finger, below the force sensor's 0.1 N step.
  s.alpha_f = {1e7, 1e7, 1e7};
  s.frs = {10, 0, 10, true};
  // VI: B_v sets the free-space speed K_f F_m / B_v (1.4 mm/s at 0.7 N), which
  // the arms (1.3 Hz, Sec. 4.2) can follow; Fig. 6.18's 20 N s/m would ask 0.35 m/s.
  s.vi = {0.5, 5000, 0, 10};
  // z: press 1.2 N from 0.2 s (the tip comes down 50 nm and is held on the
  // substrate: more than the push's own normal reaction, about 1 N here,
  // which would lift it); x, y: push along 45 deg with 0.8 N each from
  // 2.5 s (the particle needs about 0.6 N per axis), then ease to 0.4 N:
  // the push stops and the tip rests against the particle (a static
  // steady state).
  s.operators[2] = {{0.2, 0.0}, {0.7, 1.2}};
  s.operators[0] = {{2.5, 0.0}, {3.0, 0.8}, {7.0, 0.8}, {7.5, 0.4}};
  s.operators[1] = s.operators[0];
  s.slave.start_height_m = 50e-9;
  s.duration_s = 14;
  s.master.position_resolution_m = 0;
  s.notes.push_back("master positions read exactly (the 0.004 cm step is 8 nm in the plane here; "
                    "--master-resolution-m restores it)");
  return s;
}

std::vector<LinearScaling> push3d_scaling(const Push3dSetup& setup) {
  return {{setup.alpha_p[0], setup.alpha_f[0]}, {setup.alpha_p[1], setup.alpha_f[1]}, {setup.alpha_p[2], setup.alpha_f[2]}};
}

double push3d_range_rule_lateral_alpha_f(const Push3dSetup& setup, const Push3dSlave& slave) {
  return torsional_alpha_f(setup.alpha_f[2], slave.k_c_N_per_m(), slave.lateral_stiffness_N_per_m());
}

void bind_params(Push3dSetup& setup, const physics::Params& params, std::uint64_t seed) {
  setup.slave.params = params;
  setup.slave.seed = seed;
  setup.safety.slave_force_limit_N =
      params.electronics.saturation_V * params.cantilever.stiffness_N_per_m * params.electronics.sensitivity_m_per_V;
}

Push3dSession::Push3dSession(const Push3dSetup& setup, ControllerKind controller, const std::array<Operator*, 3>& hands,
                             const LoopConfig& loop_config)
    : rate_hz_(loop_config.rate_hz), scaling_(push3d_scaling(setup)) {
  master_ = std::make_unique<Virtual3DofMaster>(std::array<LinearMotorParams, 3>{setup.master, setup.master, setup.master},
                                                hands);
  slave_ = std::make_unique<Push3dSlave>(setup.slave);
  controller_ = std::make_unique<AxesController>(controller, setup.vi, setup.frs, scaling_);
  TeleopConfig config;
  config.safety = setup.safety;
  teleop_ = std::make_unique<Teleoperator3d>(master_->device(), *slave_, *controller_, config);
  loop_ = std::make_unique<FixedRateLoop>(*teleop_, loop_config);
}

Push3dRun run_push3d(const Push3dSetup& setup_in, const physics::Params& params, const Push3dRunOptions& opt) {
  if (!(opt.duration_s > 0 && opt.duration_s <= 600)) throw InputError("--duration-s must be in (0, 600] s");
  Push3dSetup setup = setup_in;
  setup.controller = opt.controller;
  bind_params(setup, params, opt.seed);
  Push3dRun run;
  run.notes = setup.notes;

  std::array<std::unique_ptr<ScriptedOperator>, 3> hands;
  for (std::size_t k = 0; k < 3; ++k) {
    if (setup.operators[k].empty()) throw InputError("push-3d: axis " + std::to_string(k) + " has no operator script");
    hands[k] = make_hand(setup.operators[k]);
  }
  LoopConfig loop;
  loop.rate_hz = opt.rate_hz;
  loop.watchdog_periods = opt.watchdog_periods;
  Push3dSession session(setup, opt.controller, {hands[0].get(), hands[1].get(), hands[2].get()}, loop);
  const Push3dSlave& slave = session.slave();
  const Teleoperator3d& teleop = session.teleoperator();
  run.particle_radius_m = slave.model().particle_radius_m;
  run.tip_radius_m = slave.model().tip_radius_m;
  run.range_rule_lateral_alpha_f = push3d_range_rule_lateral_alpha_f(setup, slave);
  const auto ticks = std::uint64_t(std::llround(opt.duration_s * opt.rate_hz));
  run.records.reserve(ticks);
  // The simulated clock, tick by tick (the record is read after each).
  for (std::uint64_t i = 0; i < ticks; ++i) {
    session.run_ticks(1);
    run.records.push_back(teleop.last_record());
  }
  run.scheduling = "simulated clock";
  run.stats = session.loop().stats();
  run.summary = summarize_push3d(run.records, setup, session.scaling());
  run.summary.fault_ticks.assign(teleop.safety().counts().begin(), teleop.safety().counts().end());
  run.summary.pushes = slave.truth().pushes;
  return run;
}

Push3dSummary summarize_push3d(const std::vector<Teleop3dRecord>& rows, const Push3dSetup& setup,
                               const std::vector<LinearScaling>& scaling) {
  Push3dSummary s;
  s.contact_time_s = s.particle_contact_time_s = kNaN;
  for (const Teleop3dRecord& r : rows) {
    if (r.substrate_contact && std::isnan(s.contact_time_s)) s.contact_time_s = r.t_s;
    if (r.particle_contact && std::isnan(s.particle_contact_time_s)) s.particle_contact_time_s = r.t_s;
  }
  if (!rows.empty()) {
    s.particle_start_m = {rows.front().particle_x_m, rows.front().particle_y_m};
    s.particle_end_m = {rows.back().particle_x_m, rows.back().particle_y_m};
    s.pushed_m = std::hypot(s.particle_end_m[0] - s.particle_start_m[0], s.particle_end_m[1] - s.particle_start_m[1]);
  }
  // Where no operator changes its force any more.
  double hold_from = 0;
  for (const auto& knots : setup.operators)
    if (!knots.empty()) hold_from = std::max(hold_from, last_hold_start(knots));
  for (std::size_t k = 0; k < 3; ++k) {
    Push3dAxisSummary& a = s.axes[k];
    a.alpha_p = scaling[k].alpha_p, a.alpha_f = scaling[k].alpha_f;
    a.force_ratio = a.position_ratio = a.master_velocity_m_per_s = a.window_start_s = a.window_end_s = kNaN;
    for (const Teleop3dRecord& r : rows) a.max_F_m_N = std::max(a.max_F_m_N, std::abs(r.master_F_N[k]));
    // The longest stretch in contact after that.
    std::size_t best_from = 0, best_n = 0, from = 0, n = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Teleop3dRecord& r = rows[i];
      const bool in = (k == 2 ? r.substrate_contact : r.particle_contact) && r.t_s >= hold_from;
      if (in) {
        if (n == 0) from = i;
        if (++n > best_n) best_n = n, best_from = from;
      } else {
        n = 0;
      }
    }
    if (best_n < 10) continue;
    const std::size_t skip = best_n * 3 / 10, first = best_from + skip, last = best_from + best_n - 1;
    double F_m = 0, F_s = 0, x_m = 0, x_s = 0;
    for (std::size_t i = first; i <= last; ++i)
      F_m += rows[i].master_F_N[k], F_s += rows[i].slave_F_N[k], x_m += rows[i].master_x_m[k], x_s += rows[i].slave_x_m[k];
    a.window_start_s = rows[first].t_s, a.window_end_s = rows[last].t_s;
    a.force_ratio = F_s != 0 ? F_m / F_s : kNaN;
    a.position_ratio = x_m != 0 ? x_s / x_m : kNaN;
    const double span = rows[last].t_s - rows[first].t_s;
    a.master_velocity_m_per_s = span > 0 ? (rows[last].master_x_m[k] - rows[first].master_x_m[k]) / span : kNaN;
  }
  return s;
}

}  // namespace telenano::haptics
