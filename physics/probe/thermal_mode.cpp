#include "physics/probe/thermal_mode.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/numerics/matrix_exponential.hpp"

namespace telenano::physics {

ThermalMode::ThermalMode(const CantileverMode& mode, double temperature_K, std::uint64_t seed)
    : k1_(mode.stiffness_N_per_m / kFirstModeShare), temperature_K_(std::max(0.0, temperature_K)), random_(seed) {
  const double w = 2.0 * std::numbers::pi * mode.resonance_Hz;
  m1_ = k1_ / (w * w);
  c1_ = m1_ * w / mode.quality_factor;
  randomize();
}

void ThermalMode::set_extra_stiffness(double k_extra) noexcept {
  k_extra_ = std::isfinite(k_extra) ? std::max(0.0, k_extra) : 0.0;
}

double ThermalMode::variance_m2() const noexcept { return kBoltzmann_J_per_K * temperature_K_ / (k1_ + k_extra_); }

void ThermalMode::randomize() noexcept {
  const double kT = kBoltzmann_J_per_K * temperature_K_;
  q_ = std::sqrt(kT / (k1_ + k_extra_)) * random_.gaussian();
  v_ = std::sqrt(kT / m1_) * random_.gaussian();
}

void ThermalMode::prepare(double dt) noexcept {
  // Recompute only when the step or the stiffness moved by more than 1e-3.
  if (dt == dt_cached_ && std::abs(k_extra_ - k_cached_) <= 1e-3 * (k1_ + k_cached_)) return;
  dt_cached_ = dt, k_cached_ = k_extra_;
  const double k = k1_ + k_extra_;
  // [q, v] in units of (1, w) and time in 1/w: A = [[0, 1], [-1, -c/(m w)]].
  const double w = std::sqrt(k / m1_);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1.0;
  a(1, 0) = -1.0;
  a(1, 1) = -c1_ / (m1_ * w);
  const Eigen::Matrix4d e = matrix_exponential(a * (w * dt));
  phi_[0][0] = e(0, 0), phi_[0][1] = e(0, 1) / w, phi_[1][0] = e(1, 0) * w, phi_[1][1] = e(1, 1);
  // Q = Σ − Φ Σ Φᵀ with Σ = diag(s_q, s_v), then its Cholesky factor.
  const double kT = kBoltzmann_J_per_K * temperature_K_;
  const double sq = kT / k, sv = kT / m1_;
  const double q00 = sq - (phi_[0][0] * phi_[0][0] * sq + phi_[0][1] * phi_[0][1] * sv);
  const double q01 = -(phi_[0][0] * phi_[1][0] * sq + phi_[0][1] * phi_[1][1] * sv);
  const double q11 = sv - (phi_[1][0] * phi_[1][0] * sq + phi_[1][1] * phi_[1][1] * sv);
  const double l00 = std::sqrt(std::max(0.0, q00));
  const double l10 = l00 > 0 ? q01 / l00 : 0.0;
  const double l11 = std::sqrt(std::max(0.0, q11 - l10 * l10));
  chol_[0][0] = l00, chol_[0][1] = 0, chol_[1][0] = l10, chol_[1][1] = l11;
}

double ThermalMode::step(double dt_s) noexcept {
  if (!(dt_s > 0.0) || temperature_K_ <= 0.0) return q_;
  prepare(dt_s);
  const double n0 = random_.gaussian(), n1 = random_.gaussian();
  const double q = phi_[0][0] * q_ + phi_[0][1] * v_ + chol_[0][0] * n0;
  const double v = phi_[1][0] * q_ + phi_[1][1] * v_ + chol_[1][0] * n0 + chol_[1][1] * n1;
  q_ = q, v_ = v;
  return q_;
}

}  // namespace telenano::physics
