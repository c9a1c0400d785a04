// The cantilever: compliance (Eq. 3.3–3.5), the point-mass parameters
// (Sec. 3.4.1, ERRATA), and the steppers' accuracy against closed forms.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "physics/probe/cantilever.hpp"
#include "physics/probe/cantilever_dynamics.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

constexpr double kPi = std::numbers::pi;

// No interaction: the free cantilever.
class NoForce final : public TipSampleForce {
 public:
  InteractionSample evaluate(double, const InteractionState&) const noexcept override { return {}; }
};

// A linear spring F = −k_s (h − h0) (a contact linearised at h0).
class LinearSpring final : public TipSampleForce {
 public:
  LinearSpring(double k_s, double h0) : k_s_(k_s), h0_(h0) {}
  InteractionSample evaluate(double h, const InteractionState&) const noexcept override {
    return {-k_s_ * (h - h0_), -k_s_, 0.0};
  }

 private:
  double k_s_, h0_;
};

// Analytic free response of m ζ̈ + c ζ̇ + k ζ = 0 from ζ(0) = ζ0, ζ̇(0) = 0.
double free_response(const CantileverMode& p, double zeta0, double t) {
  const double w = 2 * kPi * p.resonance_Hz, damping_ratio = 1.0 / (2.0 * p.quality_factor);
  const double wd = w * std::sqrt(1 - damping_ratio * damping_ratio);
  return zeta0 * std::exp(-damping_ratio * w * t) * (std::cos(wd * t) + damping_ratio * w / wd * std::sin(wd * t));
}

}  // namespace

TEST(Cantilever, EffectiveMassAndDampingFollowSec341) {
  const CantileverMode p{40.0, 150e3, 100.0};  // Table 6.2
  // ERRATA: m_c* = k_c / (4π² f_r²) (the square on f_r).
  EXPECT_NEAR(effective_mass_kg(p), 40.0 / (4 * kPi * kPi * 150e3 * 150e3), 1e-25);
  EXPECT_NEAR(effective_mass_kg(p), 4.503e-11, 0.001e-11);
  // 2 m b_c with b_c = π f_r / Q_c equals m ω_r / Q_c.
  EXPECT_NEAR(damping_N_s_per_m(p), effective_mass_kg(p) * 2 * kPi * 150e3 / 100.0, 1e-20);
}

TEST(Cantilever, LateralStiffnessOfSec754Follows) {
  // k_y = k_c / c2 with c2 = 3 L_z²/L_y², k_c = 8 N/m, L_y = 155 µm,
  // L_z = 6.7 µm: the thesis' 1427 N/m (Sec. 7.3.3, used in Eq. 7.10).
  const CantileverGeometry g;  // Sec. 7.5.4 values
  EXPECT_NEAR(lateral_stiffness_N_per_m(g, 8.0), 1427.0, 0.5);
  // And the coupling stiffness k_c / c3 = 8 / (3·6.7/310).
  EXPECT_NEAR(coupling_stiffness_N_per_m(g, 8.0), 8.0 / (1.5 * 6.7 / 155.0), 1e-9);
}

TEST(Cantilever, ComplianceMatrixIsSymmetricPositiveAndCouplesYIntoZ) {
  const CantileverGeometry g;
  const Eigen::Matrix3d c = compliance_matrix(g, 8.0);
  EXPECT_TRUE(c.isApprox(c.transpose()));
  EXPECT_GT(c.determinant(), 0.0);
  EXPECT_NEAR(c(2, 2), 1.0 / 8.0, 1e-15);
  // Eq. 3.4 is the z row of ζ = C F.
  const Eigen::Vector3d f(1e-9, 20e-9, -5e-9);
  EXPECT_NEAR((c * f)(2), measured_deflection_m(g, 8.0, f(1), f(2)), 1e-24);
  // Eq. 3.5 inverts Eq. 3.4 at constant normal force.
  const double dz = measured_deflection_m(g, 8.0, 30e-9, -5e-9) - measured_deflection_m(g, 8.0, 10e-9, -5e-9);
  EXPECT_NEAR(lateral_force_change_N(g, 8.0, dz), 20e-9, 1e-20);
  // Tilting is a rotation: it keeps the eigenvalues.
  const Eigen::Matrix3d ct = compliance_matrix_tilted(g, 8.0, 15.0 * kPi / 180.0);
  EXPECT_NEAR(ct.trace(), c.trace(), 1e-15);
  EXPECT_NEAR(ct.determinant(), c.determinant(), 1e-12 * std::abs(c.determinant()));
}

TEST(CantileverDynamics, FreeRingDownIsExactAtAnyOuterStep) {
  // The exponential step is exact for a linear system: one 1 ms step (150
  // periods) lands on the closed form, as do 1 µs and 10 µs steps.
  const CantileverMode p{8.0, 150e3, 100.0};
  const CantileverDynamics dyn(p);
  const NoForce none;
  const double zeta0 = 1e-9, base = 20e-9;
  for (double dt : {1e-6, 1e-5, 1e-3}) {
    CantileverState s;
    s.gap_m = base + zeta0;
    const int n = static_cast<int>(std::round(1e-3 / dt));
    for (int i = 0; i < n; ++i) dyn.step(none, base, base, dt, s);
    // Relative to the initial amplitude: round-off of ~1e3 matrix products.
    EXPECT_NEAR(deflection_m(s, base), free_response(p, zeta0, 1e-3), 1e-12 * zeta0) << "dt " << dt;
  }
}

TEST(CantileverDynamics, FreeResponseRecoversResonanceAndQ) {
  // Measure f and Q the way one would on a ring-down record sampled at
  // 50 points per period: zero crossings (linearly interpolated) give the
  // damped frequency f_d = f_r √(1 − 1/(4Q²)), the logarithmic decrement of
  // successive maxima δ gives Q = π / δ · √(1 + (δ/2π)²)… ≈ π/δ.
  for (const CantileverMode p : {CantileverMode{8.0, 150e3, 100.0}, CantileverMode{40.0, 400e3, 30.0},
                                   CantileverMode{2.0, 100e3, 300.0}}) {
    const CantileverDynamics dyn(p);
    const NoForce none;
    const double dt = 1.0 / (50.0 * p.resonance_Hz);
    CantileverState s;
    s.gap_m = 10e-9 + 1e-9;
    std::vector<double> t, zeta;
    for (int i = 0; i < 50 * 60; ++i) {
      t.push_back(i * dt);
      zeta.push_back(deflection_m(s, 10e-9));
      dyn.step(none, 10e-9, 10e-9, dt, s);
    }
    std::vector<double> crossings, peaks;
    for (std::size_t i = 1; i + 1 < zeta.size(); ++i) {
      if (zeta[i - 1] > 0 && zeta[i] <= 0) crossings.push_back(t[i - 1] + dt * zeta[i - 1] / (zeta[i - 1] - zeta[i]));
      if (zeta[i] > zeta[i - 1] && zeta[i] >= zeta[i + 1]) {
        // Parabolic interpolation of the maximum.
        const double a = zeta[i - 1], b = zeta[i], c = zeta[i + 1];
        peaks.push_back(b + 0.125 * (a - c) * (a - c) / (2 * b - a - c));
      }
    }
    ASSERT_GT(crossings.size(), 40u);
    ASSERT_GT(peaks.size(), 40u);
    const double fd = (crossings.size() - 1) / (crossings.back() - crossings.front());
    const double f_r = fd / std::sqrt(1.0 - 1.0 / (4.0 * p.quality_factor * p.quality_factor));
    const double delta = std::log(peaks.front() / peaks.back()) / (peaks.size() - 1);
    const double q = std::sqrt(kPi * kPi + delta * delta / 4.0) / delta;  // exact for a linear oscillator
    // Tolerances: the stepper is exact; what is left is the linear
    // interpolation of the crossings and the parabolic peaks at 50 samples
    // per period (measured: 2e-8 to 1e-7).
    EXPECT_NEAR(f_r, p.resonance_Hz, 1e-6 * p.resonance_Hz);
    EXPECT_NEAR(q, p.quality_factor, 1e-5 * p.quality_factor);
  }
}

TEST(CantileverDynamics, ContactSpringShiftsTheResonanceExactly) {
  // Against a linear contact k_s the tip rings at f_r √(1 + k_s/k_c) and
  // settles at the series-spring equilibrium: both exact for a linear force.
  const CantileverMode p{8.0, 150e3, 100.0};
  const CantileverDynamics dyn(p);
  const LinearSpring spring(24.0, 0.0);  // k_s = 3 k_c: f doubles
  CantileverState s;
  s.gap_m = 0.0;
  const double base = -4e-9;  // base pushed 4 nm "into" the spring
  std::vector<double> h;
  const double dt = 1.0 / (40.0 * 300e3);
  for (int i = 0; i < 4000; ++i) {
    dyn.step(spring, base, base, dt, s);
    h.push_back(s.gap_m);
  }
  const double eq = 8.0 * base / (8.0 + 24.0);
  int crossings = 0;
  double first = 0, last = 0;
  for (std::size_t i = 1; i < h.size(); ++i)
    if ((h[i - 1] - eq) * (h[i] - eq) < 0) {
      const double tc = (i - 1 + (h[i - 1] - eq) / (h[i - 1] - h[i])) * dt;
      if (crossings == 0) first = tc;
      last = tc;
      ++crossings;
    }
  const double fd = 0.5 * (crossings - 1) / (last - first);
  // Damping c = m ω_r/Q is unchanged, so the damping ratio halves: f_d ≈ f.
  const double w2 = 2 * kPi * 300e3, ratio = damping_N_s_per_m(p) / (2 * effective_mass_kg(p) * w2);
  EXPECT_NEAR(fd, 300e3 * std::sqrt(1 - ratio * ratio), 1e-4 * 300e3);
  for (int i = 0; i < 200; ++i) dyn.step(spring, base, base, 1e-4, s);  // 20 ms: fully settled
  EXPECT_NEAR(s.gap_m, eq, 1e-15);
}

TEST(CantileverDynamics, QuasiStaticSettleSolvesTheSeriesSprings) {
  const CantileverMode p{8.0, 150e3, 100.0};
  const CantileverDynamics dyn(p);
  const LinearSpring spring(100.0, 0.0);
  CantileverState s;
  s.gap_m = 5e-9;
  const EquilibriumReport r = dyn.settle(spring, -2e-9, s);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.jumped);
  EXPECT_NEAR(s.gap_m, 8.0 * -2e-9 / 108.0, 1e-15);
  // A long way (5 nm, marched in steps of 2 % of the distance to contact).
  EXPECT_LT(r.evaluations, 400);
  // The real-time case: the base moved 1 pm since the last equilibrium.
  const EquilibriumReport small = dyn.settle(spring, -2e-9 - 1e-12, s);
  EXPECT_NEAR(s.gap_m, 8.0 * (-2e-9 - 1e-12) / 108.0, 1e-15);
  EXPECT_LE(small.evaluations, 6);
}

TEST(CantileverDynamics, NonFiniteForcesLeaveTheStateAlone) {
  // A force law that breaks (NaN) must not poison the loop's state.
  class Broken final : public TipSampleForce {
   public:
    InteractionSample evaluate(double, const InteractionState&) const noexcept override {
      return {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
    }
  };
  const CantileverDynamics dyn({8.0, 150e3, 100.0});
  const Broken broken;
  CantileverState s;
  s.gap_m = 5e-9;
  const DynamicStepReport r = dyn.step(broken, 5e-9, 4e-9, 1e-3, s);
  EXPECT_TRUE(r.fault || r.substep_limit_hit);
  EXPECT_TRUE(std::isfinite(s.gap_m));
  EXPECT_TRUE(std::isfinite(s.gap_rate_m_per_s));
  CantileverState q;
  q.gap_m = 5e-9;
  EXPECT_FALSE(dyn.settle(broken, 4e-9, q).converged);
  EXPECT_EQ(q.gap_m, 5e-9);
}
