// Maugis-Dugdale solver in dimensionless variables (see contact_md.hpp for
// the equations, ERRATA "Maugis-Dugdale" for their corrected form and
// docs/physics.md for the derivatives used below).
#include "physics/contact/contact_md.hpp"

#include "physics/numerics/roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace telenano::physics::md {

namespace {

// The pieces of Eq. (1) at u = ln(m - 1), and their u-derivatives.
template <class T>
struct Coeffs {
  T eps, m, s, t, g, alpha, beta, alpha_u, beta_u;
};

// s - atan(s), accurate for small s (the plain difference cancels).
template <class T>
T s_minus_atan(T s) {
  if (s >= T(0.1)) return s - std::atan(s);
  const T s2 = s * s;
  T power = s * s2, sum = 0;  // s^3/3 - s^5/5 + s^7/7 - ...
  for (int k = 1; k < 80; ++k) {
    const T add = power / T(2 * k + 1);
    sum += (k % 2 ? add : -add);
    if (add <= std::numeric_limits<T>::epsilon() * sum) break;
    power *= s2;
  }
  return sum;
}

template <class T>
Coeffs<T> coeffs(T lambda, T u) {
  Coeffs<T> c;
  c.eps = std::exp(u);
  c.m = 1 + c.eps;
  c.s = std::sqrt(c.eps * (2 + c.eps));  // sqrt(m^2 - 1) without cancellation
  c.t = std::atan(c.s);                  // acos(1/m)
  c.g = s_minus_atan(c.s);
  // alpha: s + (m^2 - 2) t = (s - t) + (m^2 - 1) t
  c.alpha = lambda / 2 * (c.g + c.s * c.s * c.t);
  // s t - m + 1: for m near 1 as eps (1 + eps) - s (s - t) (both ~eps);
  // for large m directly (the first form would cancel two ~m^2 terms).
  const T f = c.eps < 1 ? c.eps * (1 + c.eps) - c.s * c.g : c.s * c.t - c.eps;
  c.beta = T(4) / 3 * lambda * lambda * f;
  // d/du = eps d/dm; d alpha/dm = lambda (m t + s/m); d beta/dm = (4 lambda^2/3)(m t/s + 1/m - 1)
  c.alpha_u = lambda * c.eps * (c.m * c.t + c.s / c.m);
  c.beta_u = T(4) / 3 * lambda * lambda * c.eps * (c.m * (c.t / c.s) - c.eps / c.m);
  return c;
}

constexpr int kLoad = 0, kPenetration = 1;
// Slack at the pull-off and separation points (dimensionless, units ~1), so
// that a value that went through SI and back still finds its point.
constexpr double kRoundoff = 1e-12;

}  // namespace

template <class T>
CurvePoint<T> Solver<T>::at_u(T u) const {
  const Coeffs<T> c = coeffs(lambda_, u);
  const T lam = lambda_;
  CurvePoint<T> p;
  p.m_minus_1 = c.eps;
  p.A = 2 / (c.beta + std::sqrt(c.beta * c.beta + 4 * c.alpha));  // positive root of alpha A^2 + beta A - 1
  const T A = p.A;
  const T h = c.s + c.m * c.m * c.t;  // s + m^2 t
  p.P = A * A * A - lam * A * A * h;
  p.D = A * A - T(4) / 3 * lam * A * c.s;
  // Derivatives along u (docs/physics.md, "Maugis-Dugdale solver").
  const T eps_over_s = std::sqrt(c.eps) / std::sqrt(2 + c.eps);
  const T s_u = c.m * eps_over_s;
  p.A_u = -(c.alpha_u * A * A + c.beta_u * A) / (2 * c.alpha * A + c.beta);
  const T h_u = 2 * c.m * (eps_over_s + c.eps * c.t);
  p.P_u = 3 * A * A * p.A_u - lam * (2 * A * p.A_u * h + A * A * h_u);
  p.D_u = 2 * A * p.A_u - T(4) / 3 * lam * (p.A_u * c.s + A * s_u);
  return p;
}

template <class T>
Point<T> Solver<T>::detach_point() const {
  const T pi = std::numbers::pi_v<T>;
  const T qa = lambda_ * pi / 4, qb = T(4) / 3 * lambda_ * lambda_ * (pi / 2 - 1);
  const T C = 2 / (qb + std::sqrt(qb * qb + 4 * qa));
  const CurvePoint<T> end = at_u(u_end_);  // the slope there: the curve at A = 1e-12
  return {T(0), -lambda_ * pi * C * C / 2, -T(4) / 3 * lambda_ * C, end.P_u / end.D_u};
}

template <class T>
T Solver<T>::u_at_A(T A) const {
  // Residual of Eq. (1) at fixed A: increasing in m, hence in u (ERRATA).
  auto residual = [&](T u) {
    const Coeffs<T> c = coeffs(lambda_, u);
    return std::pair<T, T>{c.alpha * A * A + c.beta * A - 1, c.alpha_u * A * A + c.beta_u * A};
  };
  T lo = -2, hi = 2;
  while ((residual(lo).first > 0) && (lo > -600)) lo -= 4;
  while ((residual(hi).first < 0) && (hi < 600)) hi += 4;
  return physics::bracketed_newton(residual, lo, hi);
}

template <class T>
Point<T> Solver<T>::at_A(T A) const {
  if (A <= 0) return detach_point();
  return point(at_u(u_at_A(A)));
}

template <class T>
T Solver<T>::first_minimum(int which, T u_start, T u_stop, bool& interior) const {
  auto slope = [&](T u) {
    const CurvePoint<T> c = at_u(u);
    return which == kLoad ? c.P_u : c.D_u;
  };
  const T du = T(0.05);
  T u = u_start;
  interior = false;
  while (u < u_stop) {
    const T next = std::min(u + du, u_stop);
    if (slope(next) >= 0) {
      T lo = u, hi = next;  // slope(lo) < 0 <= slope(hi): bisect to full precision
      for (int it = 0; it < 200 && hi - lo > 4 * std::numeric_limits<T>::epsilon() * (1 + std::abs(hi)); ++it) {
        const T mid = (lo + hi) / 2;
        (slope(mid) < 0 ? lo : hi) = mid;
      }
      interior = true;
      return (lo + hi) / 2;
    }
    u = next;
  }
  return u_stop;
}

template <class T>
T Solver<T>::solve_branch(int which, T target, T u_max) const {
  auto value = [&](T u) {
    const CurvePoint<T> c = at_u(u);
    return which == kLoad ? std::pair<T, T>{c.P - target, c.P_u} : std::pair<T, T>{c.D - target, c.D_u};
  };
  if (value(u_max).first >= 0) return u_max;
  T lo = u_max - 1;
  while ((value(lo).first < 0) && (lo > -600)) lo -= 2;
  return physics::bracketed_newton(value, lo, u_max);
}

template <class T>
Solver<T>::Solver(T lambda) : lambda_(lambda) {
  const T u_start = u_at_A(T(4));  // well above every pull-off radius (JKR: 1.145)
  u_end_ = u_at_A(T(1e-12));       // A ~ 0: the end of the curve
  // Minima are searched down to A = 1e-7: below it the slopes are at the
  // rounding level and a minimum there differs from the end point (A = 0)
  // by less than 1e-12 in Pbar and Dbar.
  const T u_scan_stop = u_at_A(T(1e-7));
  u_pulloff_ = first_minimum(kLoad, u_start, u_scan_stop, pulloff_interior_);
  if (!pulloff_interior_) u_pulloff_ = u_end_;
  pulloff_ = pulloff_interior_ ? point(at_u(u_pulloff_)) : detach_point();
  u_fixed_grip_ = first_minimum(kPenetration, u_start, u_scan_stop, fixed_grip_interior_);
  if (!fixed_grip_interior_) u_fixed_grip_ = u_end_;
  fixed_grip_ = fixed_grip_interior_ ? point(at_u(u_fixed_grip_)) : detach_point();
  zero_load_ = point(at_u(solve_branch(kLoad, T(0), u_pulloff_)));
}

template <class T>
bool Solver<T>::at_load(T P, Point<T>& out) const {
  if (P < pulloff_.P - kRoundoff) return false;
  if (P <= pulloff_.P) {
    out = pulloff_;  // the pull-off point itself (within rounding)
    return true;
  }
  if (!pulloff_interior_ && P < at_u(u_end_).P) {
    out = pulloff_;  // between the A = 0 end and A = 1e-12: the end point itself
    return true;
  }
  out = point(at_u(solve_branch(kLoad, P, u_pulloff_)));
  return true;
}

template <class T>
T Solver<T>::u_at_penetration(T D) const {
  return solve_branch(kPenetration, D, u_fixed_grip_);
}

template <class T>
bool Solver<T>::at_penetration(T D, Point<T>& out) const {
  if (D < fixed_grip_.D - kRoundoff) return false;
  if (D <= fixed_grip_.D) {
    out = fixed_grip_;
    return true;
  }
  if (!fixed_grip_interior_ && D < at_u(u_end_).D) {
    out = fixed_grip_;
    return true;
  }
  out = point(at_u(u_at_penetration(D)));
  return true;
}

template class Solver<double>;
template class Solver<long double>;

}  // namespace telenano::physics::md
