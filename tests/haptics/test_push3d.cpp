// The 3-DOF master (issue 17): the N-DOF interface, the virtual 3-DOF
// device, per-axis control, the 3-D pushing slave and the push-3d scenario.
// Physics asserted: the 1-DOF arm's dynamics on every axis, the 1-DOF
// controllers' steady states per axis (FRS with the arm of Eq. 5.7 at rest:
// F_m = alpha_f F_s; VI with K_v = 0: 1 + 1/K_f, ERRATA 5.14; 5.16's
// x_s = K_p/(1 + K_p) alpha_p x_m), the moving steady state of a push
// (F_m - alpha_f F_s = b_m v_m / (1 + K_f)) and the slave's sensed force
// against the pushing model's.
#include <gtest/gtest.h>

#include <cmath>

#include "haptics/control/axis_control.hpp"
#include "haptics/devices/multi_axis_master.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/session/push3d_scenario.hpp"
#include "haptics/slaves/push3d_slave.hpp"
#include "physics/core/error.hpp"
#include "tests/common/preset_params.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {

physics::Params push3d_params(const std::string& more = "") {
  const Push3dSetup s = push3d_setup();
  return test_util::preset_params(s.preset, s.preset_overrides + (more.empty() ? "" : "," + more));
}

Push3dRun run(ControllerKind kind, const std::string& more = "", std::uint64_t seed = 1) {
  const Push3dSetup s = push3d_setup();
  Push3dRunOptions o;
  o.controller = kind;
  o.duration_s = s.duration_s;
  o.seed = seed;
  return run_push3d(s, push3d_params(more), o);
}

}  // namespace

// The 1-DOF arm as an N = 1 master: the same device, the same numbers.
TEST(MultiAxisMaster, OneAxisIsTheOneDofArmUnchanged) {
  ScriptedOperator a(BuiltinProfile{}), b(BuiltinProfile{});
  VirtualMasterDevice alone(LinearMotorParams{}, &a), wrapped(LinearMotorParams{}, &b);
  AxesMaster master({&wrapped});
  ASSERT_EQ(master.dof(), 1u);
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 1e-3, f = 2.0 * std::sin(3.0 * t);
    alone.command_force(f), master.command_force(0, f);
    alone.advance(t, 1e-3), master.advance(t, 1e-3);
    ASSERT_EQ(alone.read().position_m, master.read(0).position_m) << i;  // bit for bit
    ASSERT_EQ(alone.read().operator_force_N, master.read(0).operator_force_N) << i;
  }
  EXPECT_THROW(AxesMaster({}), InputError);
  EXPECT_THROW(AxesMaster({nullptr}), InputError);
}

// Each axis of the virtual 3-DOF device is the linear-motor arm: a motor
// force F moves it at the terminal speed F / b_m (b_m = 2194 N s/m,
// Table 4.1 with K_e = 1.8 N/V) with T_m = 1.1 ms, the others stay put;
// the force command saturates at 18 N; the position reads in 0.004 cm steps.
TEST(MultiAxisMaster, VirtualThreeDofAxesAreLinearMotorArms) {
  const LinearMotorParams p;
  Virtual3DofMaster dev({p, p, p}, {nullptr, nullptr, nullptr});
  MultiAxisMaster& m = dev.device();
  ASSERT_EQ(m.dof(), 3u);
  m.command_force(1, 40.0);  // saturates at 18 N
  for (int i = 0; i < 1000; ++i) m.advance(i * 1e-3, 1e-3);
  const double v = dev.arm(1).true_velocity_m_per_s();
  // After 1 s = 900 T_m the speed is terminal to 1e-9.
  EXPECT_NEAR(v, 18.0 / p.damping_N_s_per_m(), 1e-9 * v);
  EXPECT_DOUBLE_EQ(m.motor_force_N(1), 18.0);
  EXPECT_EQ(m.read(0).position_m, 0.0);
  EXPECT_EQ(m.read(2).position_m, 0.0);
  const double x = m.read(1).position_m;
  EXPECT_NEAR(x / 40e-6, std::round(x / 40e-6), 1e-9);  // a whole number of sensor steps
  EXPECT_NEAR(x, dev.arm(1).true_position_m(), 20e-6 + 1e-12);
}

// Per axis, the 1-DOF controller with that axis' scaling: the same outputs.
TEST(AxisControl, EachAxisRunsTheOneDofController) {
  const ForceServoGains g{10, 0, 2, true};
  const std::vector<LinearScaling> s = {{2e-4, 1e7}, {3e-4, 2e7}, {2e-5, 1e6}};
  AxesController axes(ControllerKind::ForceReflectingServo, {}, g, s);
  ASSERT_EQ(axes.dof(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ForceReflectingServoController one(g, s[k]);
    ControllerInput in;
    in.dt_s = 1e-3, in.master_x_m = 1e-3 * double(k + 1), in.master_F_N = 0.5, in.slave_F_N = 3e-8;
    const ControllerOutput a = axes.step(k, in), b = one.step(in);
    EXPECT_EQ(a.master_force_N, b.master_force_N) << k;
    EXPECT_EQ(a.slave_command_m, b.slave_command_m) << k;
  }
  EXPECT_THROW(AxesController(ControllerKind::VirtualImpedance, {}, g, {}), InputError);
  EXPECT_THROW(AxesController(ControllerKind::ForceReflectingServo, {}, g, {{0, 1}}), InputError);
}

// The range rule on the torsional channel: alpha_f k_c / k_lateral; the tip
// is much stiffer across the beam than along its normal (torsion, Eq. 3.3's
// c1), so the rule's lateral alpha_f is far smaller.
TEST(AxisControl, TorsionalAlphaFFollowsTheChannelSpans) {
  EXPECT_DOUBLE_EQ(torsional_alpha_f(1e7, 8, 800), 1e5);
  EXPECT_THROW(torsional_alpha_f(1e7, 0, 800), InputError);
  Push3dSlaveConfig c;
  c.params = push3d_params();
  const Push3dSlave slave(c);
  EXPECT_GT(slave.lateral_stiffness_N_per_m(), 10 * slave.k_c_N_per_m());
  // Optical lever: S_lateral = S 3 L_z / (2 L_y) (Sec. 7.5.4's 6.7 um tip, 155 um beam).
  EXPECT_NEAR(slave.lateral_sensitivity_m_per_V() / c.params.electronics.sensitivity_m_per_V,
              3 * 6.7e-6 / (2 * 155e-6), 1e-12);
}

// Without noise the sensed in-plane force is the pushing model's force of
// the tip on the particle (F = K u from the deflections read back through
// the electronics), it points along the push, and the particle moves along it.
TEST(Push3dSlave, SensedForceIsTheModelsAndPushesAlongTheLineOfCentres) {
  for (double bearing : {0.0, 45.0, 90.0, 180.0, -60.0}) {
    Push3dSlaveConfig c;
    c.params = push3d_params("deflection_noise_pp_V=0");
    c.particle_bearing_deg = bearing;
    c.particle_clearance_m = 50e-9;
    Push3dSlave slave(c);
    const Eigen::Vector2d d(std::cos(bearing * M_PI / 180), std::sin(bearing * M_PI / 180));
    const Eigen::Vector2d p0 = slave.truth().particle_m;
    EXPECT_NEAR((p0 - (slave.contact_distance_m() + 50e-9) * d).norm(), 0, 1e-15);
    // The tip moves toward the particle at 200 nm/s for 2 s: 50 nm to contact, then a 350 nm push.
    for (int i = 1; i <= 2000; ++i) {
      const Eigen::Vector2d q = 200e-9 * (i * 1e-3) * d;
      slave.command({q.x(), q.y(), 0.0});
      slave.advance(1e-3);
    }
    const Push3dTruth& t = slave.truth();
    ASSERT_TRUE(t.particle_contact) << bearing;
    EXPECT_EQ(t.pushes, 1);
    const Eigen::Vector2d moved = t.particle_m - p0;
    EXPECT_GT(moved.dot(d), 100e-9) << bearing;             // pushed ...
    EXPECT_LT((moved - moved.dot(d) * d).norm(), 1e-15);    // ... along d
    const Push3dReading& r = slave.read();
    const Eigen::Vector2d sensed(r.force_N[0], r.force_N[1]);
    EXPECT_GT(sensed.dot(d), 10e-9) << bearing;  // the particle resists: tens of nN against the push
    // 1e-6: the electronics' gains reproduce S to round-off only (measured 2e-8).
    EXPECT_NEAR((sensed - t.force_N.head<2>()).norm(), 0, 1e-6 * t.force_N.norm()) << bearing;
  }
}

// push-3d with FRS (seeded, 5 mV deflection noise): contact, a push of more
// than a micrometre, and at the static end (every operator holding) the
// force ratios F_m / F_s = alpha_f on every axis (the arm at rest:
// tau_m + F_m = 0; within 0.5 %: the deflection noise, measured 0.14 %) and
// the position ratios x_s / x_m = K_p/(1 + K_p) alpha_p (5.16, to 0.5 %).
TEST(Push3dScenario, FrsReachesContactPushesAndReflectsAlphaF) {
  const Push3dRun r = run(ControllerKind::ForceReflectingServo);
  const Push3dSummary& s = r.summary;
  const Push3dSetup setup = push3d_setup();
  EXPECT_TRUE(std::isfinite(s.contact_time_s));
  EXPECT_TRUE(std::isfinite(s.particle_contact_time_s));
  EXPECT_GT(s.particle_contact_time_s, s.contact_time_s);  // down first, then across
  EXPECT_EQ(s.pushes, 1);
  EXPECT_GT(s.pushed_m, 1e-6);
  // Along the 45 deg line of centres.
  EXPECT_NEAR(s.particle_end_m[0] - s.particle_start_m[0], s.particle_end_m[1] - s.particle_start_m[1], 1e-12);
  const double K = setup.frs.K_p / (1 + setup.frs.K_p);
  for (std::size_t k = 0; k < 3; ++k) {
    const Push3dAxisSummary& a = s.axes[k];
    ASSERT_TRUE(std::isfinite(a.force_ratio)) << k;
    EXPECT_NEAR(a.force_ratio / a.alpha_f, 1.0, 5e-3) << k;
    EXPECT_NEAR(a.position_ratio / (K * a.alpha_p), 1.0, 5e-3) << k;
    EXPECT_LE(a.max_F_m_N, 1.2 + 1e-9) << k;
  }
  for (std::size_t k = 0; k < s.fault_ticks.size(); ++k) EXPECT_EQ(s.fault_ticks[k], 0u) << fault_name(k);
  // The master stays inside its 20 mm travel.
  for (const Teleop3dRecord& row : r.records)
    for (double x : row.master_x_m) ASSERT_LT(std::abs(x), 0.01);
}

// While the particle slides, the FRS master moves at v_m where
// tau_m + F_m = b_m v_m (Eq. 5.7, no acceleration), i.e.
// F_m - alpha_f F_s = b_m v_m / (1 + K_f): checked on the push's mean
// (4.5-6.5 s) to 2 % (the stick-slip ripple of the push averages out).
TEST(Push3dScenario, FrsPushMovesAtTheArmsSteadySpeed) {
  const Push3dRun r = run(ControllerKind::ForceReflectingServo);
  const Push3dSetup setup = push3d_setup();
  const double b = setup.master.damping_N_s_per_m();
  for (std::size_t k = 0; k < 2; ++k) {
    double F_m = 0, F_s = 0, x0 = 0, x1 = 0, t0 = 0, t1 = 0;
    int n = 0;
    for (const Teleop3dRecord& row : r.records) {
      if (row.t_s < 4.5 || row.t_s > 6.5) continue;
      ASSERT_TRUE(row.particle_contact) << row.t_s;
      if (n++ == 0) x0 = row.master_x_m[k], t0 = row.t_s;
      x1 = row.master_x_m[k], t1 = row.t_s;
      F_m += row.master_F_N[k], F_s += row.slave_F_N[k];
    }
    const double excess = (F_m - setup.alpha_f[k] * F_s) / n, v = (x1 - x0) / (t1 - t0);
    EXPECT_GT(v, 0.5e-3) << k;
    EXPECT_NEAR(excess / (b * v / (1 + setup.frs.K_f)), 1.0, 0.02) << k;
  }
}

// VI with K_v = 0 on every axis: F_m / (alpha_f F_s) = 1 + 1/K_f (ERRATA
// 5.14) at the static end, to 0.5 %.
TEST(Push3dScenario, ViReflectsOnePlusOneOverKf) {
  const Push3dRun r = run(ControllerKind::VirtualImpedance);
  const Push3dSetup setup = push3d_setup();
  EXPECT_TRUE(std::isfinite(r.summary.contact_time_s));
  EXPECT_GT(r.summary.pushed_m, 0.3e-6);
  for (const Push3dAxisSummary& a : r.summary.axes)
    EXPECT_NEAR(a.force_ratio / (a.alpha_f * (1 + 1 / setup.vi.K_f)), 1.0, 5e-3);
}

// Seeded: the same seed gives the same run, another seed another noise.
TEST(Push3dScenario, ReproducibleWithItsSeed) {
  const Push3dRun a = run(ControllerKind::ForceReflectingServo, "", 7), b = run(ControllerKind::ForceReflectingServo, "", 7),
                  c = run(ControllerKind::ForceReflectingServo, "", 8);
  ASSERT_EQ(a.records.size(), b.records.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    ASSERT_EQ(a.records[i].slave_F_N, b.records[i].slave_F_N) << i;
    ASSERT_EQ(a.records[i].particle_x_m, b.records[i].particle_x_m) << i;
    differs = differs || a.records[i].slave_F_N != c.records[i].slave_F_N;
  }
  EXPECT_TRUE(differs);
}
