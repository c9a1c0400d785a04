// AFM tip shapes as height functions: T(r) ≥ 0 is the height of the tip's
// surface above its apex at lateral distance r from the tip axis, T(0) = 0
// (ERRATA.md, "AFM imaging"). Both shapes are convex and axially symmetric.
#pragma once

#include <string>

namespace telenano::physics {

struct TipShape {
  enum class Kind {
    sphere,  // a ball of radius R: T = R − √(R² − r²) for r ≤ R, no tip beyond
    cone,    // a cone of half angle ψ (side to axis) whose apex is a sphere of
             // radius R, blended where they are tangent (r = R·cos ψ)
  };
  Kind kind = Kind::sphere;
  double apex_radius_m = 30e-9;  // R
  double half_angle_deg = 20;    // ψ, cone only

  static TipShape sphere(double radius_m) { return {Kind::sphere, radius_m, 0}; }
  static TipShape cone(double half_angle_deg, double apex_radius_m) {
    return {Kind::cone, apex_radius_m, half_angle_deg};
  }

  // T(r); +infinity where the tip has no surface (a sphere beyond r = R), so
  // that such offsets never touch the sample.
  double height_at(double r_m) const;
  // An upper bound on the distance r at which T(r) − slope·r can still be
  // below `rise` (infinity when the cone's side is no steeper than `slope`).
  // The dilation uses it to size the tip footprint.
  double reach_m(double rise_m, double slope) const;
  // Throws telenano::InputError for a non-positive radius or an angle outside (0, 90).
  void validate() const;
  // "sphere R=3e-08 m" or "cone psi=20 deg R=3e-08 m", for metadata and messages.
  std::string describe() const;
};

}  // namespace telenano::physics
