// Thermal motion of the cantilever's first flexural mode: the fluctuation-
// dissipation force of its damping at the temperature T drives the mode,
//     m₁ q̈ + c₁ q̇ + (k₁ + k_x) q = F_th(t),   ⟨F_th(t) F_th(t')⟩ = 2 k_B T c₁ δ(t − t'),
// so that ⟨q²⟩ = k_B T / (k₁ + k_x) (equipartition). For a rectangular beam
// of static end stiffness k_c the first mode's modal stiffness is
// k₁ = k_c α₁⁴/12 with α₁ = 1.8751 (k₁ = 1.0302 k_c): the first mode holds
// 12/α₁⁴ = 0.971 of the end's total thermal deflection k_B T / k_c, the
// higher modes the rest (Butt & Jaschke 1995, Nanotechnology 6:1). Its mass
// and damping follow from f_r and Q_c (m₁ = k₁/ω_r², c₁ = m₁ ω_r/Q_c); k_x
// is the stiffening a contact adds (−dF/dh ≥ 0 at the equilibrium).
//
// Stepping is exact for any dt: the mean over dt is Φ = exp(A dt) and the
// noise added is Gaussian with covariance Σ − Φ Σ Φᵀ, Σ = diag(k_B T/k,
// k_B T/m₁) the stationary covariance, so samples at a 1 kHz loop and at
// 1 MS/s have the same statistics. The higher modes (6.27 f_r and above)
// are not simulated. No allocation after construction.
#pragma once

#include <cstdint>

#include "physics/core/seeded_random.hpp"
#include "physics/probe/cantilever.hpp"

namespace telenano::physics {

constexpr double kBoltzmann_J_per_K = 1.380649e-23;
// 12/α₁⁴, α₁ = 1.875104: the first mode's share of k_B T / k_c (Butt & Jaschke 1995).
constexpr double kFirstModeShare = 0.9707;

class ThermalMode {
 public:
  ThermalMode(const CantileverMode& mode, double temperature_K, std::uint64_t seed);

  // The contact's stiffening of the mode [N/m] (negative values count as 0).
  void set_extra_stiffness(double k_extra_N_per_m) noexcept;
  // Advance by dt and return the mode's deflection q [m].
  double step(double dt_s) noexcept;
  double deflection_m() const noexcept { return q_; }
  // Draw q and q̇ from the stationary distribution.
  void randomize() noexcept;

  double modal_stiffness_N_per_m() const noexcept { return k1_; }
  double temperature_K() const noexcept { return temperature_K_; }
  // k_B T / (k₁ + k_x): the mode's mean-square deflection [m²].
  double variance_m2() const noexcept;

 private:
  void prepare(double dt_s) noexcept;
  double k1_, m1_, c1_, temperature_K_, k_extra_ = 0;
  double q_ = 0, v_ = 0;
  // Cached exact step for (dt, k_extra).
  double dt_cached_ = -1, k_cached_ = -1;
  double phi_[2][2] = {{1, 0}, {0, 1}}, chol_[2][2] = {{0, 0}, {0, 0}};
  core::SeededRandom random_;
};

}  // namespace telenano::physics
