#include "physics/probe/cantilever.hpp"

#include <cmath>
#include <numbers>

namespace telenano::physics {

double effective_mass_kg(const CantileverMode& p) {
  const double w = 2.0 * std::numbers::pi * p.resonance_Hz;
  return p.stiffness_N_per_m / (w * w);
}

double damping_N_s_per_m(const CantileverMode& p) {
  const double b_c = std::numbers::pi * p.resonance_Hz / p.quality_factor;  // Eq. 3.6
  return 2.0 * effective_mass_kg(p) * b_c;
}

ComplianceCoefficients compliance_coefficients(const CantileverGeometry& g) {
  const double rz = g.tip_height_m / g.length_m;
  ComplianceCoefficients c;
  c.c1 = 2.0 * rz * rz + (g.thickness_m * g.thickness_m) / (g.width_m * g.width_m);
  c.c2 = 3.0 * rz * rz;
  c.c3 = 1.5 * rz;
  return c;
}

Eigen::Matrix3d compliance_matrix(const CantileverGeometry& g, double k) {
  const ComplianceCoefficients c = compliance_coefficients(g);
  Eigen::Matrix3d m;
  m << c.c1, 0.0, 0.0,  //
      0.0, c.c2, c.c3,  //
      0.0, c.c3, 1.0;
  return m / k;
}

Eigen::Matrix3d compliance_matrix_tilted(const CantileverGeometry& g, double k, double tilt_rad) {
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0,  //
      0.0, c, -s,      //
      0.0, s, c;
  return r * compliance_matrix(g, k) * r.transpose();
}

double lateral_stiffness_N_per_m(const CantileverGeometry& g, double k) { return k / compliance_coefficients(g).c2; }
double coupling_stiffness_N_per_m(const CantileverGeometry& g, double k) { return k / compliance_coefficients(g).c3; }

double measured_deflection_m(const CantileverGeometry& g, double k, double fy, double fz) {
  return (compliance_coefficients(g).c3 * fy + fz) / k;  // Eq. 3.4
}

double lateral_force_change_N(const CantileverGeometry& g, double k, double dzeta) {
  return k * dzeta / compliance_coefficients(g).c3;  // Eq. 3.5
}

}  // namespace telenano::physics
