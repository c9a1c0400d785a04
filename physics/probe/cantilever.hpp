// The AFM cantilever as a force sensor and a point-mass oscillator.
//  - Compliance matrix (Eq. 3.3): ζ = C F with
//      C = (1/k_c) [[c1, 0, 0], [0, c2, c3], [0, c3, 1]],
//      c1 = 2 L_z²/L_y² + t_c²/L_x², c2 = 3 L_z²/L_y², c3 = 3 L_z / (2 L_y),
//    L_x the width, L_y the length, L_z the tip height, t_c the thickness.
//    So k_y = k_c / c2 and the y–z coupling stiffness is k_c / c3
//    (called both k_xy and k_yz in Sec. 7.3.3, ERRATA).
//  - The measured deflection ζ_z = (c3 F_y + F_z) / k_c (Eq. 3.4), and a
//    change of ζ_z at constant normal force gives ΔF_y = k_c Δζ_z / c3 (3.5).
//  - Point mass (Sec. 3.4.1, Eq. 3.6, 6.8): m_c* = k_c / (4π² f_r²) (ERRATA:
//    the square on f_r is missing in Sec. 7.3.3), b_c = π f_r / Q_c, so the
//    viscous coefficient 2 m_c* b_c = m_c* ω_r / Q_c.
#pragma once

#include <Eigen/Core>

namespace telenano::physics {

// The normal (z) bending mode of the cantilever (named apart from the
// parameter-file group physics::CantileverParams, which carries these and
// the geometry).
struct CantileverMode {
  double stiffness_N_per_m = 8.0;    // k_c
  double resonance_Hz = 150e3;       // f_r (100–400 kHz for the PSI piezolevers)
  double quality_factor = 100.0;     // Q_c in air
};

// Beam and tip dimensions of Eq. 3.3 (defaults: Sec. 7.5.4's cantilever).
struct CantileverGeometry {
  double width_m = 50e-6;       // L_x
  double length_m = 155e-6;     // L_y
  double tip_height_m = 6.7e-6; // L_z
  double thickness_m = 1e-6;    // t_c (not given in the thesis; only c1 uses it)
};

// m_c* = k_c / (4π² f_r²)  (Sec. 3.4.1; ERRATA for Sec. 7.3.3).
double effective_mass_kg(const CantileverMode& p);
// 2 m_c* b_c with b_c = π f_r / Q_c (Eq. 3.6): the coefficient of ζ̇.
double damping_N_s_per_m(const CantileverMode& p);
// The natural period 1 / f_r.
inline double period_s(const CantileverMode& p) { return 1.0 / p.resonance_Hz; }

// c1, c2, c3 of Eq. 3.3.
struct ComplianceCoefficients {
  double c1 = 0, c2 = 0, c3 = 0;
};
ComplianceCoefficients compliance_coefficients(const CantileverGeometry& g);
// C of Eq. 3.3 [m/N], in the cantilever's own frame (x across, y along the
// beam, z normal).
Eigen::Matrix3d compliance_matrix(const CantileverGeometry& g, double stiffness_N_per_m);
// The same compliance seen in the sample frame when the cantilever is tilted
// by α about the x axis (Sec. 3.3): R_x(α) C R_x(α)ᵀ.
Eigen::Matrix3d compliance_matrix_tilted(const CantileverGeometry& g, double stiffness_N_per_m, double tilt_rad);
// Lateral stiffness k_y = k_c / c2 and coupling stiffness k_c / c3 (Sec. 7.3.3).
double lateral_stiffness_N_per_m(const CantileverGeometry& g, double stiffness_N_per_m);
double coupling_stiffness_N_per_m(const CantileverGeometry& g, double stiffness_N_per_m);
// Eq. 3.4: the measured normal deflection under a lateral and a normal force.
double measured_deflection_m(const CantileverGeometry& g, double stiffness_N_per_m, double lateral_force_N,
                             double normal_force_N);
// Eq. 3.5: the lateral-force change behind a change of the measured ζ_z.
double lateral_force_change_N(const CantileverGeometry& g, double stiffness_N_per_m, double deflection_change_m);

}  // namespace telenano::physics
