// VI (Eq. 5.12) and FRS (Eq. 5.15): steady-state ratios against the closed
// forms 5.13, ERRATA's corrected 5.14 and 5.16. The plants are those the
// closed forms assume: master and slave follow their commands (first-order
// lags, so the loop settles), the sample a spring F_s = K x_s. Tolerance
// 1e-6 relative: the runs are long enough for the slowest pole to decay
// below that.
#include <gtest/gtest.h>

#include <algorithm>

#include "doubles.hpp"
#include "haptics/control/controllers.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "physics/core/error.hpp"

using namespace telenano;
using namespace telenano::haptics;

namespace {
struct SteadyState {
  double x_m, x_s, F_m, F_s;
};

// Master and slave follow their commands through lags tau; master force
// commands become positions through compliance c (Eq. 5.16's assumption).
SteadyState settle(Controller& ctl, double F_m, double K, double c, double tau_s, double dt, int steps) {
  double x_m = 0, x_s = 0, F_s = 0;
  for (int i = 0; i < steps; ++i) {
    F_s = K * std::max(0.0, x_s);
    ControllerInput in;
    in.dt_s = dt, in.master_x_m = x_m, in.master_F_N = F_m, in.slave_x_m = x_s, in.slave_F_N = F_s;
    const ControllerOutput out = ctl.step(in);
    const double master_target = out.master_position_mode ? out.master_position_ref_m : c * out.master_force_N;
    x_m += dt / tau_s * (master_target - x_m);
    x_s += dt / tau_s * (out.slave_command_m - x_s);
  }
  return {x_m, x_s, F_m, K * std::max(0.0, x_s)};
}
}  // namespace

TEST(Controllers, VirtualImpedanceMatchesCorrected514) {
  VirtualImpedanceGains g{0.1, 50, 1000, 5};
  const LinearScaling s{1e-3, 1e3};
  const double K = 10;
  VirtualImpedanceController vi(g, s);
  const SteadyState ss = settle(vi, 1.0, K, 1.0, 5e-3, 1e-4, 100000);
  // ERRATA 5.14: K_v/(alpha_p K K_f) + alpha_f (1 + 1/K_f) = 2e4 + 1200.
  EXPECT_NEAR(vi_steady_force_ratio(g, s, K), 21200, 1e-9);
  EXPECT_NEAR(ss.F_m / ss.F_s / vi_steady_force_ratio(g, s, K), 1.0, 1e-6);
  // 5.13: x_m / x_s = 1 / alpha_p.
  EXPECT_NEAR(ss.x_m / ss.x_s * s.alpha_p, 1.0, 1e-6);
  EXPECT_NEAR(vi_steady_position_ratio(s), 1e3, 1e-9);
}

// The experiment's K_v = 0 (Fig. 6.18): the corrected 5.14 stays finite,
// F_m / F_s = alpha_f (1 + 1/K_f), whatever the sample stiffness.
TEST(Controllers, VirtualImpedanceWithZeroKv) {
  VirtualImpedanceGains g{0.1, 20, 0, 20};
  const LinearScaling s{15e-9, 1e8};
  for (double K : {8.0, 40.0, 100.0}) {
    VirtualImpedanceController vi(g, s);
    const SteadyState ss = settle(vi, 1.0, K, 1.0, 1e-3, 1e-4, 100000);
    EXPECT_NEAR(ss.F_m / (s.alpha_f * ss.F_s), 1.05, 1e-6) << "K = " << K;
    EXPECT_NEAR(ss.x_s / (s.alpha_p * ss.x_m), 1.0, 1e-6);
  }
}

TEST(Controllers, ForceReflectingServoMatches516) {
  const ForceServoGains g{4, 0, 3};
  const LinearScaling s{0.5, 0.2};
  const double k_c = 2;
  ForceReflectingServoController frs(g, s);
  const SteadyState ss = settle(frs, 1.0, k_c, 1.0, 5e-3, 1e-4, 100000);
  // 5.16: (1 + K_p)/(k_c alpha_p K_f K_p) + alpha_f (1 + 1/K_f) = 5/12 + 0.8/3.
  EXPECT_NEAR(frs_steady_force_ratio(g, s, k_c), 5.0 / 12 + 0.8 / 3, 1e-12);
  EXPECT_NEAR(ss.F_m / ss.F_s / frs_steady_force_ratio(g, s, k_c), 1.0, 1e-6);
  EXPECT_NEAR(ss.x_m / ss.x_s / frs_steady_position_ratio(g, s), 1.0, 1e-6);
  EXPECT_NEAR(frs_steady_position_ratio(g, s), 2.0 * 1.25, 1e-12);
}

// With the physical master of Eq. 5.7 (the linear-motor model in torque
// mode) the arm comes to rest only where tau_m + F_m = 0, i.e. F_m = alpha_f F_s
// exactly; the position ratio keeps 5.16's K_p/(1 + K_p). Sec. 6.7.1's scaling.
TEST(Controllers, ForceReflectingServoWithLinearMotorMaster) {
  LinearMotorParams p;
  p.position_resolution_m = 0, p.force_resolution_N = 0;
  struct Hand final : Operator {
    double force_N(double, double, double) noexcept override { return 2.0; }
  } hand;
  VirtualMasterDevice master(p, &hand);
  const ForceServoGains g{10, 0, 2};
  const LinearScaling s{4e-3, 2e6};
  ForceReflectingServoController frs(g, s);
  double x_s = 0, F_s = 0;
  const double dt = 1e-3, tau = 10e-3, k = 8;
  for (int i = 0; i < 5000; ++i) {
    F_s = k * std::max(0.0, x_s);
    const MasterSample m = master.read();
    ControllerInput in;
    in.dt_s = dt, in.master_x_m = m.position_m, in.master_F_N = m.operator_force_N, in.slave_x_m = x_s, in.slave_F_N = F_s;
    const ControllerOutput out = frs.step(in);
    master.command_force(out.master_force_N);
    master.advance(i * dt, dt);
    x_s += dt / tau * (out.slave_command_m - x_s);
  }
  const MasterSample m = master.read();
  EXPECT_NEAR(m.operator_force_N / (s.alpha_f * F_s), 1.0, 1e-6);
  EXPECT_NEAR(x_s / (s.alpha_p * m.position_m), 10.0 / 11.0, 1e-6);
}

// 5.15 at its fixed point (for a stage with its own closed loop): the same
// steady state as 5.16 without feeding back the measured x_s.
TEST(Controllers, ForceReflectingServoAtFixedPointKeeps516) {
  ForceServoGains g{4, 0, 3, true};
  const LinearScaling s{0.5, 0.2};
  ForceReflectingServoController frs(g, s);
  ControllerInput in;
  in.dt_s = 1e-3, in.master_x_m = 2.0, in.slave_x_m = 123.0;  // x_s is not used
  EXPECT_NEAR(frs.step(in).slave_command_m, 4.0 / 5.0 * 0.5 * 2.0, 1e-15);
  const SteadyState ss = settle(frs, 1.0, 2.0, 1.0, 5e-3, 1e-4, 100000);
  EXPECT_NEAR(ss.F_m / ss.F_s / frs_steady_force_ratio(g, s, 2.0), 1.0, 1e-6);
  EXPECT_NEAR(ss.x_m / ss.x_s / frs_steady_position_ratio(g, s), 1.0, 1e-6);
}

TEST(Controllers, RejectBadGains) {
  EXPECT_THROW(VirtualImpedanceController({0, 0, 0, 1}, {1, 1}), InputError);
  EXPECT_THROW(VirtualImpedanceController({0.1, 20, 0, 20}, {0, 1}), InputError);
  EXPECT_THROW(ForceReflectingServoController({0, 0, 2}, {1, 1}), InputError);
  EXPECT_STREQ(controller_name(ControllerKind::VirtualImpedance), "vi");
  EXPECT_STREQ(controller_name(ControllerKind::ForceReflectingServo), "frs");
}
