#include "app/training/tip_damage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/core/error.hpp"

namespace telenano::training {

TipDamageModel::TipDamageModel(const TipMaterial& material, double tip_radius_m, double reduced_modulus_Pa,
                               double tip_poisson_ratio)
    : material_(material), radius_m_(tip_radius_m), E_star_Pa_(reduced_modulus_Pa), nu_(tip_poisson_ratio) {
  if (!(tip_radius_m > 0 && reduced_modulus_Pa > 0 && material.yield_strength_Pa > 0 && material.fracture_strength_Pa > 0))
    throw InputError("tip damage: radius, modulus and strengths must be positive");
}

DamageCheck TipDamageModel::check(const TipContactLoad& load) const noexcept {
  DamageCheck c;
  const double P = load.hertz_load_N;
  if (!(P > 0)) return c;
  constexpr double pi = std::numbers::pi;
  c.peak_pressure_Pa = std::cbrt(6 * P * E_star_Pa_ * E_star_Pa_ / (pi * pi * pi * radius_m_ * radius_m_));
  const double mu = std::abs(load.lateral_N) / P;
  c.trailing_tension_Pa = c.peak_pressure_Pa * ((1 - 2 * nu_) / 3 + (4 + nu_) * pi * mu / 8);
  c.normal_ratio = c.peak_pressure_Pa / (kYieldFactor * material_.yield_strength_Pa);
  c.lateral_ratio = mu > 0 ? c.trailing_tension_Pa / material_.fracture_strength_Pa : 0.0;
  return c;
}

double TipDamageModel::normal_limit_N() const noexcept {
  constexpr double pi = std::numbers::pi;
  const double p = kYieldFactor * material_.yield_strength_Pa;
  return pi * pi * pi * radius_m_ * radius_m_ * p * p * p / (6 * E_star_Pa_ * E_star_Pa_);
}

double TipDamageModel::blunt(double peak_ratio) noexcept {
  if (peak_ratio > 1) radius_m_ *= std::pow(peak_ratio, 1.5);
  return radius_m_;
}

}  // namespace telenano::training
