// One-dimensional root finding shared by the contact solvers.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

namespace telenano::physics {

// Safeguarded Newton on a bracket [lo, hi] where f changes sign: Newton
// steps while they stay inside the bracket and shrink it fast enough,
// bisection otherwise; stops at full precision of T. `f(x)` returns
// {value, derivative}. No allocation, no exceptions.
template <class T, class F>
T bracketed_newton(F f, T lo, T hi) {
  const T flo = f(lo).first, fhi = f(hi).first;
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  if (flo > 0) std::swap(lo, hi);  // now f(lo) < 0 < f(hi)
  T x = (lo + hi) / 2;
  T step_old = std::abs(hi - lo), step = step_old;
  std::pair<T, T> fd = f(x);
  T fx = fd.first, dx = fd.second;
  for (int it = 0; it < 300; ++it) {
    const bool newton_outside = ((x - hi) * dx - fx) * ((x - lo) * dx - fx) > 0;
    const bool newton_slow = std::abs(2 * fx) > std::abs(step_old * dx);
    step_old = step;
    if (newton_outside || newton_slow || dx == 0) {
      step = (hi - lo) / 2;
      x = lo + step;
    } else {
      step = fx / dx;
      const T before = x;
      x -= step;
      if (x == before) return x;
    }
    if (std::abs(step) <= 4 * std::numeric_limits<T>::epsilon() * std::abs(x) + std::numeric_limits<T>::min()) return x;
    fd = f(x);
    fx = fd.first;
    dx = fd.second;
    if (fx == 0) return x;
    (fx < 0 ? lo : hi) = x;
  }
  return x;
}

}  // namespace telenano::physics
