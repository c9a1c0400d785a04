// The piezo stage (Sec. 3.5, Eq. 3.7/5.8): closed-loop settling near the
// thesis' 25 ms (x, y) and 20 ms (z), sensor resolution and noise, and the
// open-loop hysteresis, creep and drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/stage/piezo_hysteresis.hpp"
#include "physics/stage/piezo_stage.hpp"

using namespace telenano;
using namespace telenano::physics;
using namespace telenano::core;

namespace {

// 2 % settling time of one axis after a step of `step_m` at t = 0, with
// the sensor noise off (the 2 % band of a 0.5 µm step is 10 nm, inside the
// 20 nm p-p noise).
double settling_time_s(int axis, double step_m, double dt_s, double* overshoot = nullptr) {
  PiezoStageConfig p;
  for (auto& a : p.axes) a.sensor_noise_pp_m = 0.0, a.sensor_resolution_m = 0.0;
  PiezoStage stage(p);
  const Eigen::Vector3d start(40e-6, 40e-6, 40e-6);
  stage.reset(start);
  Eigen::Vector3d target = start;
  target[axis] += step_m;
  // Settling is to the final value: the loop holds the sensor reading at
  // the target, and the LVDT's 0.1 % hysteresis puts the stage a few tens
  // of nm beside it.
  std::vector<double> x;
  for (int i = 1; i * dt_s <= 0.2; ++i) {
    stage.step(dt_s, target);
    x.push_back(stage.position_m()[axis]);
  }
  const double final_value = x.back();
  double last_outside = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = x[i] - final_value;
    peak = std::max(peak, e);
    if (std::abs(e) > 0.02 * std::abs(step_m)) last_outside = (i + 1) * dt_s;
  }
  EXPECT_NEAR(final_value, target[axis], 0.001 * 100e-6);  // within the sensor hysteresis
  if (overshoot) *overshoot = peak / step_m;
  return last_outside;
}

}  // namespace

TEST(PiezoStage, ClosedLoopStepSettlesNearTheThesisTimes) {
  // Fig. 3.17: 0.5 µm moves; settling 25 ms for x, y and 20 ms for z.
  // Tolerance ±15 %: the thesis reads the times off a plot.
  for (int axis = 0; axis < 3; ++axis) {
    double overshoot = 0;
    const double ts = settling_time_s(axis, 0.5e-6, 1e-3, &overshoot);
    const double expected = axis < 2 ? 25e-3 : 20e-3;
    EXPECT_NEAR(ts, expected, 0.15 * expected) << "axis " << axis;
    EXPECT_LT(overshoot, 0.02) << "axis " << axis;  // the notch leaves no ringing
  }
}

TEST(PiezoStage, StepIsTheSameAtAnyOuterRate) {
  // The control runs at its own 20 kHz: 1 kHz and 100 kHz callers agree.
  const double a = settling_time_s(0, 0.5e-6, 1e-3), b = settling_time_s(0, 0.5e-6, 1e-5);
  EXPECT_NEAR(a, b, 1e-3);
}

TEST(PiezoStage, SensorHasTenNanometreResolutionAndTwentyNanometrePeakToPeakNoise) {
  PiezoStage stage;
  stage.reset(Eigen::Vector3d(50e-6, 50e-6, 50e-6));
  std::vector<double> measured, actual;
  for (int i = 0; i < 2000; ++i) {  // 2 s at 1 kHz
    stage.step(1e-3, Eigen::Vector3d(50e-6, 50e-6, 50e-6));
    measured.push_back(stage.measured_m()[0]);
    actual.push_back(stage.position_m()[0]);
  }
  // Every reading is a multiple of the 10 nm resolution.
  for (double m : measured) ASSERT_NEAR(std::remainder(m, 10e-9), 0.0, 1e-15);
  const auto [mn, mx] = std::minmax_element(measured.begin(), measured.end());
  const double pp = *mx - *mn;
  // 20 nm p-p of noise, read through 10 nm quantisation: 20 or 30 nm.
  EXPECT_GE(pp, 20e-9 - 1e-12);
  EXPECT_LE(pp, 30e-9 + 1e-12);
  // The loop (≈ 25 Hz wide) filters the 2 kHz-wide noise: the actual
  // position jitters far less than the reading.
  const auto [an, ax] = std::minmax_element(actual.begin(), actual.end());
  EXPECT_LT(*ax - *an, 0.5 * pp);
  // And it holds the reference on average.
  double mean = 0;
  for (double a : actual) mean += a / actual.size();
  EXPECT_NEAR(mean, 50e-6, 3e-9);
}

TEST(PiezoStage, NoiseIsSeeded) {
  const auto run = [](std::uint64_t seed) {
    PiezoStageConfig p;
    p.seed = seed;
    PiezoStage s(p);
    s.reset(Eigen::Vector3d(1e-6, 1e-6, 1e-6));
    for (int i = 0; i < 100; ++i) s.step(1e-3, Eigen::Vector3d(1e-6, 1e-6, 1e-6));
    return s.position_m();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(PiezoHysteresis, FullRangeLoopIsFourPercentWide) {
  // Table 3.2: open-loop hysteresis < 4 %: the widest gap between the
  // rising and falling branches of a full-range cycle over the range.
  const double range = 100e-6;
  PrandtlIshlinskii h(range / 2, range / 2, 0.04);
  h.reset(0.0);
  const int n = 1000;
  std::vector<double> up(n + 1), down(n + 1);
  for (int i = 0; i <= n; ++i) up[i] = h.update(range * i / n);
  for (int i = n; i >= 0; --i) down[i] = h.update(range * i / n);
  double widest = 0;
  for (int i = 0; i <= n; ++i) widest = std::max(widest, down[i] - up[i]);
  EXPECT_NEAR(widest / range, 0.04, 0.001);
  EXPECT_NEAR(up[n], range, 1e-12);  // end to end
  EXPECT_NEAR(down[0], 0.0, 1e-12);
}

TEST(PiezoStage, OpenLoopShowsHysteresisAndClosedLoopOnlyTheSensors) {
  for (bool closed : {false, true}) {
    PiezoStageConfig p;
    p.closed_loop = closed;
    for (auto& a : p.axes) a.creep_per_decade = 0.0, a.sensor_noise_pp_m = 0.0;
    PiezoStage stage(p);
    stage.reset(Eigen::Vector3d(0, 0, 0));
    // Reach 50 µm from below, then from above (via 100 µm).
    const auto go = [&](double target) {
      for (int i = 0; i < 500; ++i) stage.step(1e-3, Eigen::Vector3d(target, target, target));
      return stage.position_m()[0];
    };
    const double from_below = go(50e-6);
    go(100e-6);
    const double from_above = go(50e-6);
    if (closed) {
      // What is left is the LVDT's 0.1 % (Table 3.2): the loop follows the
      // sensor, whose rising branch reads low, so from below the stage ends
      // high. ±20 nm: the 10 nm resolution on each reading.
      EXPECT_NEAR(from_above - from_below, -0.001 * 100e-6, 20e-9);
    } else {
      EXPECT_GT(from_above - from_below, 0.03 * 100e-6);  // a ~4 % loop
      EXPECT_LT(from_above - from_below, 0.045 * 100e-6);
    }
  }
}

TEST(PiezoStage, OpenLoopCreepsLogarithmicallyAndDrifts) {
  PiezoStageConfig p;
  p.closed_loop = false;
  for (auto& a : p.axes) a.hysteresis_fraction = 0.0, a.creep_per_decade = 0.01;
  p.axes[2].drift_m_per_s = 1e-9;  // 1 nm/s thermal drift on z only
  PiezoStage stage(p);
  stage.reset(Eigen::Vector3d(10e-6, 10e-6, 10e-6));
  const Eigen::Vector3d target(20e-6, 20e-6, 20e-6);  // a 10 µm move
  double t = 0;
  const auto run_to = [&](double until) {
    while (t < until - 1e-12) {
      stage.step(1e-2, target);
      t += 1e-2;
    }
    return stage.position_m();
  };
  // Open loop the Q = 20 axis rings for a while (decay time 2Q/ω = 25 ms
  // at 250 Hz); from 0.3 s on only creep and drift move it.
  const Eigen::Vector3d early = run_to(0.3), late = run_to(30.0);
  // Two decades of creep at 1 % per decade of the 10 µm move: ≈ 0.2 µm
  // (the five lags give 1.97 decades' worth between 0.3 s and 30 s).
  EXPECT_NEAR(late[0] - early[0], 0.197e-6, 0.01e-6);
  // z adds the drift: 29.7 s × 1 nm/s.
  EXPECT_NEAR((late[2] - early[2]) - (late[0] - early[0]), 29.7e-9, 0.5e-9);
}
