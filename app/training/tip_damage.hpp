// The tip-damage model of the trainer (issue 15): when the load on the tip's
// contact exceeds what the apex material bears, the attempt records a damage
// event (like a crash) and the tip is blunted for the rest of the attempt.
//
// Derivation (docs/training.md "Tip damage"). The tip's apex is a sphere of
// radius R on a contact of reduced modulus E* (1/E* = (1 - nu_t^2)/E_t +
// (1 - nu_s^2)/E_s). A Hertzian load P gives the contact radius
// a = (3 P R / (4 E*))^(1/3) and the peak pressure
//     p0 = 3 P / (2 pi a^2) = (6 P E*^2 / (pi^3 R^2))^(1/3)
// (Johnson, Contact Mechanics, 1985, Sec. 4.2). Two limits:
//  - normal: the material first yields below the surface when p0 = 1.60 Y
//    (von Mises, nu = 0.3; Johnson Sec. 6.2), Y the yield strength;
//  - lateral: a tangential force Q on the sliding contact (mu = Q/P) adds a
//    tensile stress at the trailing edge,
//     sigma_t = p0 [(1 - 2 nu_t)/3 + (4 + nu_t) pi mu / 8]
//    (Hamilton & Goodman, J. Appl. Mech. 33, 1966: the stress that starts
//    the ring and lateral cracks of brittle materials), and a brittle tip
//    (silicon, silicon nitride) fractures when sigma_t reaches sigma_f.
// The load P is the Hertzian one: for the adhesive contacts (DMT, MD) the
// measured force plus the pull-off force (DMT: P_H = F + 2 pi R w), so that
// the adhesion loads the apex as it does in reality.
// Blunting: an overload flattens the apex until it carries the episode's
// peak load at the critical pressure, R' = R (p0_peak / p0_crit)^(3/2)
// (p0 ~ R^(-2/3) at a given load); the damage threshold of the blunted tip is
// higher, so only a larger load damages it again.
#pragma once

#include <string>

#include "app/training/course.hpp"

namespace telenano::training {

struct TipContactLoad {
  double hertz_load_N = 0;    // P (compressive > 0)
  double lateral_N = 0;       // Q (magnitude)
};

struct DamageCheck {
  double peak_pressure_Pa = 0;    // p0
  double trailing_tension_Pa = 0; // sigma_t
  double normal_ratio = 0;        // p0 / (1.60 Y)
  double lateral_ratio = 0;       // sigma_t / sigma_f
  bool damaging() const { return normal_ratio > 1 || lateral_ratio > 1; }
  // The worse of the two ratios decides the kind.
  const char* kind() const { return lateral_ratio > normal_ratio ? "lateral" : "normal"; }
};

// The apex limits of one tip against one counterface.
class TipDamageModel {
 public:
  TipDamageModel(const TipMaterial& material, double tip_radius_m, double reduced_modulus_Pa, double tip_poisson_ratio);

  DamageCheck check(const TipContactLoad& load) const noexcept;
  double radius_m() const noexcept { return radius_m_; }
  // The largest Hertzian load the tip bears without friction (p0 = 1.60 Y):
  // P = pi^3 R^2 (1.60 Y)^3 / (6 E*^2).
  double normal_limit_N() const noexcept;
  // The radius after an overload whose worst ratio was `peak_ratio` (> 1):
  // R (ratio)^(3/2); the model is then for that radius.
  double blunt(double peak_ratio) noexcept;

  static constexpr double kYieldFactor = 1.60;  // p0 at first yield / Y (Johnson Sec. 6.2)

 private:
  TipMaterial material_;
  double radius_m_, E_star_Pa_, nu_;
};

// One damage event of an attempt.
struct DamageEvent {
  double t_s = 0;
  std::string kind;                // normal | lateral
  double load_N = 0, lateral_N = 0;
  double peak_ratio = 0;           // worst stress / limit during the overload
  double radius_before_m = 0, radius_after_m = 0;
};

}  // namespace telenano::training
