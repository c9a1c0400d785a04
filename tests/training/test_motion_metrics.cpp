// The master-motion metrics (app/training/motion_metrics.hpp) on traces whose
// answers are computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "app/training/motion_metrics.hpp"

using telenano::training::motion_metrics;

namespace {
// A trace sampled at 1 kHz as the attempts record it.
void sample(double T, double (*x)(double, double), double L, std::vector<double>& t, std::vector<double>& v) {
  for (int i = 0; i <= int(std::lround(T * 1000)); ++i) t.push_back(i * 1e-3), v.push_back(x(i * 1e-3 / T, L));
}
}  // namespace

// A minimum-jerk move x = L (10 s^3 - 15 s^4 + 6 s^5), s = t/T: its jerk is
// (L/T^3)(60 - 360 s + 360 s^2), whose square integrates to 720 L^2 / T^5,
// so NJ = sqrt(T^5/(2 L^2) * 720 L^2/T^5) = sqrt(360) = 18.974 for any L, T.
// Path length L. The 10 ms third difference is second-order accurate and the
// arm rests before and after (minimum jerk starts and ends at rest with no
// acceleration, so the padding adds nothing false): 1 % is ample.
TEST(MotionMetrics, MinimumJerkMoveHasTheTextbookNormalisedJerk) {
  std::vector<double> t, x;
  sample(2.0, [](double s, double L) { return L * (10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s); }, 5e-3, t, x);
  const auto m = motion_metrics(t, x);
  EXPECT_NEAR(m.path_length_m, 5e-3, 1e-12);
  EXPECT_NEAR(m.duration_s, 2.0, 1e-12);
  EXPECT_NEAR(m.normalized_jerk, std::sqrt(360.0), 0.01 * std::sqrt(360.0));
  // Scale free: ten times the size, the same NJ.
  std::vector<double> t2, x2;
  sample(2.0, [](double s, double L) { return L * (10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s); }, 5e-2, t2, x2);
  EXPECT_NEAR(motion_metrics(t2, x2).normalized_jerk, m.normalized_jerk, 1e-9 * m.normalized_jerk);
}

// Constant speed v from rest to rest, abruptly (the arm is at rest before
// and after the trace): at the start the third differences of ..0, 0, 0, vh,
// 2vh.. are vh and -vh, the same at the stop, so the squared jerk integrates
// to 4 (v/h^2)^2 h = 4 v^2/h^3 and NJ = sqrt(T^5/(2 v^2 T^2) 4 v^2/h^3) =
// sqrt(2) (T/h)^(3/2) = sqrt(2) 150^1.5 = 2598.08 for T = 1.5 s, h = 10 ms
// (the interior of a line has no jerk at all). Path v T = 3 mm.
TEST(MotionMetrics, AbruptConstantSpeedMoveByHand) {
  std::vector<double> t, x;
  sample(1.5, [](double s, double L) { return L * s; }, 3e-3, t, x);
  const auto m = motion_metrics(t, x);
  EXPECT_NEAR(m.path_length_m, 3e-3, 1e-12);
  EXPECT_NEAR(m.normalized_jerk, std::sqrt(2.0) * std::pow(150.0, 1.5), 1e-6 * 2598.08);
}

// Out and back, 1 mm each way: path 2 mm (not the 0 of the net move). A
// move that stops halfway (two minimum-jerk moves of L/2 in T/2 each) has
// 2 * 720 (L/2)^2/(T/2)^5 = 11520 L^2/T^5 of squared jerk: NJ = sqrt(5760)
// = 75.9, four times the single move's (2 % for the resampling).
TEST(MotionMetrics, PathCountsBothWaysAndHesitationRaisesJerk) {
  std::vector<double> t, x;
  sample(2.0, [](double s, double L) { return s < 0.5 ? 2 * L * s : 2 * L * (1 - s); }, 1e-3, t, x);
  EXPECT_NEAR(motion_metrics(t, x).path_length_m, 2e-3, 1e-12);
  std::vector<double> t1, x1, t2, x2;
  auto mj = [](double s, double L) { return L * (10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s); };
  sample(2.0, mj, 1e-3, t1, x1);
  sample(2.0, [](double s, double L) {
    const double u = s < 0.5 ? s / 0.5 : (s - 0.5) / 0.5;
    const double k = 10 * u * u * u - 15 * u * u * u * u + 6 * u * u * u * u * u;
    return s < 0.5 ? 0.5 * L * k : 0.5 * L + 0.5 * L * k;  // two half moves
  }, 1e-3, t2, x2);
  EXPECT_NEAR(motion_metrics(t2, x2).normalized_jerk, std::sqrt(5760.0), 0.02 * std::sqrt(5760.0));
  EXPECT_NEAR(motion_metrics(t1, x1).normalized_jerk, std::sqrt(360.0), 0.01 * std::sqrt(360.0));
}

TEST(MotionMetrics, StillArmHasNoPathAndNoJerk) {
  const auto m = motion_metrics({0, 0.5, 1}, {1e-3, 1e-3, 1e-3});
  EXPECT_EQ(m.path_length_m, 0);
  EXPECT_EQ(m.normalized_jerk, 0);
}
