// The Maugis-Dugdale fast path for the real-time loop: the displacement-
// controlled MD curve of one lambda, tabulated in its dimensionless
// variables. For a penetration delta the table gives the load, the contact
// radius and the contact stiffness dP/d delta on the branch that is stable
// under fixed grips; below the fixed-grip separation the contact is
// detached.
//
// Variable: xi = (Dbar - Dbar_min)^(1/4) on a uniform grid. At Dbar_min the
// load has a square-root singularity in Dbar (d Dbar/dA = 0 there), which is
// smooth in xi (a function of xi^2); the fourth root also puts the nodes
// densely where the curve turns (near the separation the features can be
// 1e-4 wide in Dbar, e.g. lambda ~ 1), and for large Dbar, Pbar ~ xi^6 is
// smooth. Each interval holds a cubic Hermite polynomial of Pbar(xi) and
// A(xi) built from exact node values and exact derivatives
// (4 xi^3 P_u / D_u), so the error is O(h^4): with 1024 nodes up to
// Dbar = 1e4 it is ~1e-6 or less (benchmark `telenano bench md` measures it
// against the exact solver and reports it).
// Beyond the table the exact solver answers (in_table = false).
//
// at_penetration() allocates nothing and throws nothing.
#pragma once

#include <cmath>
#include <vector>

#include "physics/contact/contact.hpp"
#include "physics/contact/contact_md.hpp"

namespace telenano::physics {

class MdTable {
 public:
  struct Options {
    int nodes = 1024;                      // grid points in xi (>= 8)
    double max_penetration_dimless = 1e4;  // Dbar at the end of the table
  };
  struct Result {
    double load_N = 0;
    double contact_radius_m = 0;
    double stiffness_N_per_m = 0;  // dP/d delta (infinite at the fixed-grip separation)
    bool in_contact = false;
    bool in_table = true;
  };

  // InputError when the inputs are invalid or w = 0 (MD needs adhesion).
  explicit MdTable(const ContactInputs& in, Options options);
  explicit MdTable(const ContactInputs& in) : MdTable(in, Options{}) {}

  double lambda() const { return solver_.lambda(); }
  double min_penetration_m() const { return D_min_ * units_.delta_m; }
  double max_penetration_m() const { return D_max_ * units_.delta_m; }
  const MaugisUnits& units() const { return units_; }
  const md::Solver<double>& solver() const { return solver_; }

  // Dimensionless core: Pbar, A and dPbar/dDbar at Dbar. False when detached.
  bool eval_dimless(double D, double& P, double& A, double& dP_dD) const noexcept {
    const double x = D - D_min_;
    if (x < 0) return false;
    const double q = std::sqrt(x);
    const double xi = std::sqrt(q);
    const double s = xi * inv_h_;
    if (!(s < intervals_)) return exact_dimless(D, P, A, dP_dD);
    const int i = static_cast<int>(s);
    const double t = s - i;
    const double* c = &coeffs_[8 * static_cast<std::size_t>(i)];
    P = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    A = c[4] + t * (c[5] + t * (c[6] + t * c[7]));
    const double dP_dt = c[1] + t * (2 * c[2] + 3 * t * c[3]);
    // dP/dD = (dP/dt)(dt/dxi)(dxi/dD) = dP_dt inv_h / (4 xi^3)
    dP_dD = dP_dt * inv_h_ / (4 * std::max(xi * q, 1e-300));
    return true;
  }

  Result at_penetration(double delta_m) const noexcept {
    Result r;
    double P, A, dP_dD;
    const double D = delta_m * inv_delta_unit_;
    if (!eval_dimless(D, P, A, dP_dD)) return r;
    r.in_contact = true;
    r.in_table = D <= D_max_;
    r.load_N = P * units_.P_N;
    r.contact_radius_m = A * units_.a_m;
    r.stiffness_N_per_m = dP_dD * stiffness_unit_;
    return r;
  }

 private:
  bool exact_dimless(double D, double& P, double& A, double& dP_dD) const noexcept;
  md::Solver<double> solver_;
  MaugisUnits units_;
  double inv_delta_unit_ = 0, stiffness_unit_ = 0;
  double D_min_ = 0, D_max_ = 0, xi_max_ = 0, inv_h_ = 0;
  int intervals_ = 0;
  std::vector<double> coeffs_;  // per interval: Pbar c0..c3, A c0..c3 (one 64-byte line)
};

}  // namespace telenano::physics
