#include "physics/imaging/tip_shape.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "physics/core/error.hpp"

namespace telenano::physics {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
double radians(double deg) { return deg * std::numbers::pi / 180; }
}  // namespace

double TipShape::height_at(double r) const {
  const double R = apex_radius_m;
  if (kind == Kind::sphere) return r <= R ? R - std::sqrt(std::max(0.0, R * R - r * r)) : kInf;
  // Cone: the apex sphere up to the tangent circle r0 = R cos ψ (height
  // t0 = R(1 − sin ψ)), then the side, rising by cot ψ per unit r.
  const double psi = radians(half_angle_deg);
  const double r0 = R * std::cos(psi);
  if (r <= r0) return R - std::sqrt(std::max(0.0, R * R - r * r));
  return R * (1 - std::sin(psi)) + (r - r0) / std::tan(psi);
}

double TipShape::reach_m(double rise_m, double slope) const {
  if (kind == Kind::sphere) return apex_radius_m;
  // Beyond r0, T(r) − slope·r = t0 − r0·cot ψ + r·(cot ψ − slope), a line:
  // it reaches `rise` at r*; below r0 the sphere part is at most R wide.
  const double psi = radians(half_angle_deg), cot = 1 / std::tan(psi);
  const double r0 = apex_radius_m * std::cos(psi), t0 = apex_radius_m * (1 - std::sin(psi));
  if (cot <= slope) return kInf;
  return std::max(r0, (rise_m - t0 + r0 * cot) / (cot - slope));
}

void TipShape::validate() const {
  if (!(std::isfinite(apex_radius_m) && apex_radius_m > 0))
    throw InputError("tip: apex radius must be positive, not " + std::to_string(apex_radius_m) + " m");
  if (kind == Kind::cone && !(half_angle_deg > 0 && half_angle_deg < 90))
    throw InputError("tip: cone half angle must be in (0, 90) degrees, not " + std::to_string(half_angle_deg));
}

std::string TipShape::describe() const {
  std::ostringstream s;
  if (kind == Kind::sphere)
    s << "sphere R=" << apex_radius_m << " m";
  else
    s << "cone psi=" << half_angle_deg << " deg R=" << apex_radius_m << " m";
  return s.str();
}

}  // namespace telenano::physics
