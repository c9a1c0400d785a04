// Maugis-Dugdale contact (thesis Eq. 6.17 as corrected in ERRATA), solved
// in Maugis' DIMENSIONLESS variables: A = a/a_unit, P = Pbar P_unit,
// delta = Dbar delta_unit (units in contact.hpp, maugis_units()), lambda the
// transition parameter. Callers in SI use ContactModel (contact.hpp).
//
//   (1) (lambda A^2/2)[s + (m^2-2) t] + (4 lambda^2 A/3)[s t - m + 1] = 1
//   (2) Pbar = A^3 - lambda A^2 [s + m^2 t]
//   (3) Dbar = A^2 - (4/3) lambda A s
// with m = c/a > 1, s = sqrt(m^2 - 1), t = acos(1/m) = atan(s).
//
// The curve is parametrised by u = ln(m - 1): for fixed m, (1) is a quadratic
// in A with the positive root A = 2/(beta + sqrt(beta^2 + 4 alpha)); A
// decreases monotonically from infinity (u -> -inf, m -> 1, JKR-like core)
// to 0 (u -> +inf, m -> inf: a vanishing contact inside a finite Dugdale
// zone). Working with eps = m - 1 directly and with the series of
// s - atan(s) for small s avoids the cancellations of the printed form, so the
// same code is accurate for lambda from 1e-3 to 1e3 (tests compare double
// against long double). Analytic u-derivatives drive safeguarded Newton
// steps; pull-off and the fixed-grip separation are the first local minima
// of Pbar and Dbar along decreasing A (found by a scan, then bisection).
// No allocation, no exceptions after construction.
#pragma once

namespace telenano::physics::md {

template <class T>
struct Point {
  T A = 0;      // contact radius
  T P = 0;      // load
  T D = 0;      // penetration
  T dP_dD = 0;  // slope of the curve dPbar/dDbar (infinite where d Dbar/dA = 0)
};

// A point with its derivatives along the curve parameter u = ln(m - 1).
template <class T>
struct CurvePoint {
  T A, P, D;
  T A_u, P_u, D_u;
  T m_minus_1;
};

template <class T>
class Solver {
 public:
  // lambda in (0, 1e6]; construction finds pull-off, zero load and the
  // fixed-grip separation (a few hundred curve evaluations).
  explicit Solver(T lambda);
  T lambda() const { return lambda_; }

  CurvePoint<T> at_u(T u) const;
  // The end of the curve at A -> 0: C = mA solves
  // (lambda pi/4) C^2 + (4 lambda^2/3)(pi/2 - 1) C = 1, Pbar = -lambda pi C^2/2,
  // Dbar = -(4/3) lambda C.
  Point<T> detach_point() const;
  // The curve at contact radius A >= 0 (either branch).
  Point<T> at_A(T A) const;
  T u_at_A(T A) const;

  const Point<T>& pulloff() const { return pulloff_; }        // min Pbar (load control)
  const Point<T>& zero_load() const { return zero_load_; }    // Pbar = 0, stable branch
  const Point<T>& fixed_grip() const { return fixed_grip_; }  // min Dbar (displacement control)
  bool pulloff_at_zero_radius() const { return !pulloff_interior_; }

  // Stable branches; false (and `out` untouched) when detached.
  bool at_load(T P, Point<T>& out) const;
  bool at_penetration(T D, Point<T>& out) const;
  // The curve parameter of a point on the stable displacement branch
  // (for tables that need a smooth parameter).
  T u_at_penetration(T D) const;

 private:
  T lambda_;
  T u_pulloff_, u_fixed_grip_, u_end_;
  bool pulloff_interior_ = false, fixed_grip_interior_ = false;
  Point<T> pulloff_, zero_load_, fixed_grip_;
  Point<T> point(const CurvePoint<T>& c) const { return {c.A, c.P, c.D, c.P_u / c.D_u}; }
  // u where Pbar (which = 0) or Dbar (which = 1) equals target on u <= u_max,
  // where that quantity decreases in u.
  T solve_branch(int which, T target, T u_max) const;
  T first_minimum(int which, T u_start, T u_stop, bool& interior) const;
};

extern template class Solver<double>;
extern template class Solver<long double>;

}  // namespace telenano::physics::md
