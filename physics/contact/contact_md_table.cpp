// Building the MD fast-path table (contact_md_table.hpp): exact node values
// and derivatives from md::Solver, cubic Hermite coefficients per interval.
#include "physics/contact/contact_md_table.hpp"

#include <algorithm>

#include "physics/core/error.hpp"

namespace telenano::physics {

namespace {

double checked_lambda(const ContactInputs& in) {
  auto model = make_contact_model(ContactModelKind::md, in);  // validates the inputs
  if (!(in.work_J_per_m2 > 0)) throw InputError("MD table: the work of adhesion must be > 0");
  return model->maugis_lambda();
}

}  // namespace

MdTable::MdTable(const ContactInputs& in, Options options) : solver_(checked_lambda(in)), units_(maugis_units(in)) {
  if (options.nodes < 8) throw InputError("MD table: at least 8 nodes");
  inv_delta_unit_ = 1.0 / units_.delta_m;
  stiffness_unit_ = units_.P_N / units_.delta_m;
  D_min_ = solver_.fixed_grip().D;
  D_max_ = std::max(options.max_penetration_dimless, D_min_ + 1.0);
  xi_max_ = std::sqrt(std::sqrt(D_max_ - D_min_));
  intervals_ = options.nodes - 1;
  const double h = xi_max_ / intervals_;
  inv_h_ = 1.0 / h;

  // Node values and d/dxi at xi_i = i h: xi^4 = D - D_min, so
  // dxi/du = D_u/(4 xi^3) and d/dxi = 4 xi^3 (d/du)/D_u.
  std::vector<double> P(options.nodes), A(options.nodes), dP(options.nodes), dA(options.nodes);
  auto derivatives_at = [&](double xi, double& dPx, double& dAx) {
    const md::CurvePoint<double> c = solver_.at_u(solver_.u_at_penetration(D_min_ + xi * xi * xi * xi));
    dPx = 4 * xi * xi * xi * c.P_u / c.D_u;
    dAx = 4 * xi * xi * xi * c.A_u / c.D_u;
    return c;
  };
  for (int i = 0; i < options.nodes; ++i) {
    const double xi = i * h;
    if (i == 0) {
      // The end point is exact; its slope in xi is zero: the curve is a
      // smooth function of q = xi^2 there.
      P[0] = solver_.fixed_grip().P;
      A[0] = solver_.fixed_grip().A;
      dP[0] = dA[0] = 0;
    } else {
      const md::CurvePoint<double> c = derivatives_at(xi, dP[i], dA[i]);
      P[i] = c.P;
      A[i] = c.A;
    }
  }
  // Cubic Hermite on t in [0, 1]: c0 + c1 t + c2 t^2 + c3 t^3.
  coeffs_.resize(8 * static_cast<std::size_t>(intervals_));
  auto hermite = [h](double* c, double y0, double y1, double d0, double d1) {
    c[0] = y0;
    c[1] = h * d0;
    c[2] = 3 * (y1 - y0) - h * (2 * d0 + d1);
    c[3] = 2 * (y0 - y1) + h * (d0 + d1);
  };
  for (int i = 0; i < intervals_; ++i) {
    double* c = &coeffs_[8 * static_cast<std::size_t>(i)];
    hermite(c, P[i], P[i + 1], dP[i], dP[i + 1]);
    hermite(c + 4, A[i], A[i + 1], dA[i], dA[i + 1]);
  }
}

bool MdTable::exact_dimless(double D, double& P, double& A, double& dP_dD) const noexcept {
  md::Point<double> p;
  if (!solver_.at_penetration(D, p)) return false;
  P = p.P;
  A = p.A;
  dP_dD = p.dP_dD;
  return true;
}

}  // namespace telenano::physics
