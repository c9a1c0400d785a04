// Lemke's method with lexicographic pivoting, and the warm start from a
// previous basis (physics/numerics/lcp.hpp).
#include "physics/numerics/lcp.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::physics {

namespace {

constexpr int kCols = 2 * kLcpMaxSize + 2;  // w (n), z (n), z0, rhs
constexpr double kSignTolerance = 1e-13;    // of the problem's scale
constexpr double kPivotTolerance = 1e-13;   // of the entering column's largest entry

double problem_scale(const LcpProblem& p) noexcept {
  double s = 0;
  for (int i = 0; i < p.n; ++i) s = std::max(s, std::abs(p.q[std::size_t(i)]));
  return s > 0 ? s : 1.0;
}

// z_Z from M_ZZ z_Z = -q_Z for the basis flags, then w = M z + q. False
// when the basis matrix is singular or a condition fails.
bool solve_basis(const LcpProblem& p, const std::array<bool, kLcpMaxSize>& z_basic, LcpSolution& s) noexcept {
  const int n = p.n;
  std::array<int, kLcpMaxSize> idx{};
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (z_basic[std::size_t(i)]) idx[std::size_t(k++)] = i;
  // LU with partial pivoting of the k x k basis matrix (multipliers kept
  // below the diagonal, rows permuted through perm).
  std::array<double, kLcpMaxSize * kLcpMaxSize> a;  // the leading k x k block is filled below
  std::array<int, kLcpMaxSize> perm;
  auto A = [&](int r, int c) -> double& { return a[std::size_t(r * kLcpMaxSize + c)]; };
  auto orig = [&](int r, int c) { return p.at(idx[std::size_t(r)], idx[std::size_t(c)]); };
  double big = 0;
  for (int r = 0; r < k; ++r) {
    perm[std::size_t(r)] = r;
    for (int c = 0; c < k; ++c) {
      A(r, c) = orig(r, c);
      big = std::max(big, std::abs(A(r, c)));
    }
  }
  for (int c = 0; c < k; ++c) {
    int piv = c;
    for (int r = c + 1; r < k; ++r)
      if (std::abs(A(r, c)) > std::abs(A(piv, c))) piv = r;
    if (!(std::abs(A(piv, c)) > 1e-14 * big)) return false;
    if (piv != c) {
      for (int j = 0; j < k; ++j) std::swap(A(piv, j), A(c, j));
      std::swap(perm[std::size_t(piv)], perm[std::size_t(c)]);
    }
    const double inv = 1.0 / A(c, c);
    for (int r = c + 1; r < k; ++r) {
      const double f = A(r, c) * inv;
      A(r, c) = f;
      if (f == 0.0) continue;
      for (int j = c + 1; j < k; ++j) A(r, j) -= f * A(c, j);
    }
  }
  auto solve = [&](const std::array<double, kLcpMaxSize>& rhs, std::array<double, kLcpMaxSize>& out) {
    std::array<double, kLcpMaxSize> y;
    for (int r = 0; r < k; ++r) {
      double v = rhs[std::size_t(perm[std::size_t(r)])];
      for (int j = 0; j < r; ++j) v -= A(r, j) * y[std::size_t(j)];
      y[std::size_t(r)] = v;
    }
    for (int r = k - 1; r >= 0; --r) {
      double v = y[std::size_t(r)];
      for (int j = r + 1; j < k; ++j) v -= A(r, j) * out[std::size_t(j)];
      out[std::size_t(r)] = v / A(r, r);
    }
  };
  std::array<double, kLcpMaxSize> b, x, res, dx;
  for (int r = 0; r < k; ++r) b[std::size_t(r)] = -p.q[std::size_t(idx[std::size_t(r)])];
  solve(b, x);
  // Two steps of iterative refinement against the unfactored system: they
  // recover the digits elimination loses on a badly scaled basis.
  for (int pass = 0; pass < 2; ++pass) {
    for (int r = 0; r < k; ++r) {
      double v = b[std::size_t(r)];
      for (int c = 0; c < k; ++c) v -= orig(r, c) * x[std::size_t(c)];
      res[std::size_t(r)] = v;
    }
    solve(res, dx);
    for (int r = 0; r < k; ++r) x[std::size_t(r)] += dx[std::size_t(r)];
  }
  const double tol = kSignTolerance * problem_scale(p);
  s.z.fill(0.0);
  for (int r = 0; r < k; ++r) {
    if (!std::isfinite(x[std::size_t(r)])) return false;
    s.z[std::size_t(idx[std::size_t(r)])] = x[std::size_t(r)];
  }
  // The basic rows hold (w_i = 0) to the tolerance.
  for (int r = 0; r < k; ++r) {
    double v = -b[std::size_t(r)];
    for (int c = 0; c < k; ++c) v += orig(r, c) * x[std::size_t(c)];
    if (!(std::abs(v) <= tol)) return false;
  }
  // z may be slightly negative at round-off: the scale of z is that of
  // q / M, so compare z against q's scale divided by the matrix's.
  const double z_tol = big > 0 ? tol / big : tol;
  for (int r = 0; r < k; ++r) {
    double& z = s.z[std::size_t(idx[std::size_t(r)])];
    if (z < -z_tol) return false;
    z = std::max(z, 0.0);
  }
  for (int i = 0; i < n; ++i) {
    if (z_basic[std::size_t(i)]) {
      s.w[std::size_t(i)] = 0.0;
      continue;
    }
    double w = p.q[std::size_t(i)];
    for (int r = 0; r < k; ++r) w += p.at(i, idx[std::size_t(r)]) * x[std::size_t(r)];
    if (w < -tol) return false;
    s.w[std::size_t(i)] = std::max(w, 0.0);
  }
  for (int i = 0; i < n; ++i) s.z_basic[std::size_t(i)] = z_basic[std::size_t(i)];
  s.status = LcpStatus::solved;
  return true;
}

struct Tableau {
  std::array<double, kLcpMaxSize * kCols> t;  // rows 0..n-1, columns 0..2n+1 are filled by solve_lcp
  std::array<int, kLcpMaxSize> basis;
  int n = 0;
  double& at(int r, int c) noexcept { return t[std::size_t(r * kCols + c)]; }
  int rhs() const noexcept { return 2 * n + 1; }
  int z0() const noexcept { return 2 * n; }

  void pivot(int r, int c) noexcept {
    const int cols = 2 * n + 2;
    const double inv = 1.0 / at(r, c);
    for (int j = 0; j < cols; ++j) at(r, j) *= inv;
    at(r, c) = 1.0;
    for (int i = 0; i < n; ++i) {
      if (i == r) continue;
      const double f = at(i, c);
      if (f == 0.0) continue;
      for (int j = 0; j < cols; ++j) at(i, j) -= f * at(r, j);
      at(i, c) = 0.0;
    }
    basis[std::size_t(r)] = c;
  }
};

// The lexicographic minimum ratio row for the entering column c, or -1
// (a ray). Rows of B^-1 sit in the w columns of the tableau.
int ratio_row(Tableau& T, int c) noexcept {
  const int n = T.n;
  double colmax = 0;
  for (int i = 0; i < n; ++i) colmax = std::max(colmax, std::abs(T.at(i, c)));
  const double eps = kPivotTolerance * std::max(colmax, 1e-300);
  int best = -1;
  double best_ratio = 0;
  for (int i = 0; i < n; ++i) {
    const double d = T.at(i, c);
    if (!(d > eps)) continue;
    const double ratio = T.at(i, T.rhs()) / d;
    if (best < 0) {
      best = i, best_ratio = ratio;
      continue;
    }
    const double tie = 1e-12 * (1.0 + std::abs(best_ratio));
    if (ratio < best_ratio - tie) {
      best = i, best_ratio = ratio;
    } else if (ratio <= best_ratio + tie) {
      // Tie: z0 leaves first (the algorithm then ends); else compare the
      // rows of B^-1 divided by the pivot, column by column.
      if (T.basis[std::size_t(best)] == T.z0()) continue;
      if (T.basis[std::size_t(i)] == T.z0()) {
        best = i, best_ratio = ratio;
        continue;
      }
      const double db = T.at(best, c);
      for (int j = 0; j < n; ++j) {
        const double a = T.at(i, j) / d, b = T.at(best, j) / db;
        const double jt = 1e-12 * (std::abs(a) + std::abs(b));
        if (a < b - jt) {
          best = i, best_ratio = ratio;
          break;
        }
        if (a > b + jt) break;
      }
    }
  }
  return best;
}

}  // namespace

void solve_lcp(const LcpProblem& p, LcpSolution& s, const LcpSolution* previous) noexcept {
  s.status = LcpStatus::bad_input;
  s.pivots = 0;
  s.warm = false;
  const int n = p.n;
  if (n < 0 || n > kLcpMaxSize) return;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(p.q[std::size_t(i)])) return;
    for (int j = 0; j < n; ++j)
      if (!std::isfinite(p.at(i, j))) return;
  }
  // The previous basis first (it may be `s` itself).
  std::array<bool, kLcpMaxSize> warm_basis{};
  const bool have_warm = previous && previous->status == LcpStatus::solved;
  if (have_warm) warm_basis = previous->z_basic;
  s.z.fill(0.0);
  s.w.fill(0.0);
  s.z_basic.fill(false);
  // q >= 0: z = 0.
  bool trivial = true;
  for (int i = 0; i < n; ++i) trivial = trivial && p.q[std::size_t(i)] >= 0;
  if (trivial) {
    for (int i = 0; i < n; ++i) s.w[std::size_t(i)] = p.q[std::size_t(i)];
    s.status = LcpStatus::solved;
    return;
  }
  if (have_warm && solve_basis(p, warm_basis, s)) {
    s.warm = true;
    return;
  }

  Tableau T;
  T.n = n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      T.at(i, j) = i == j ? 1.0 : 0.0;
      T.at(i, n + j) = -p.at(i, j);
    }
    T.at(i, T.z0()) = -1.0;
    T.at(i, T.rhs()) = p.q[std::size_t(i)];
    T.basis[std::size_t(i)] = i;
  }
  // z0 enters at the most negative q (ties: the largest index, the
  // lexicographic choice for B = I).
  int r = 0;
  for (int i = 1; i < n; ++i)
    if (p.q[std::size_t(i)] <= p.q[std::size_t(r)]) r = i;
  int leaving = T.basis[std::size_t(r)];
  T.pivot(r, T.z0());
  ++s.pivots;
  const int max_pivots = 50 * n + 50;
  s.status = LcpStatus::pivot_limit;
  while (s.pivots < max_pivots) {
    const int entering = leaving < n ? leaving + n : leaving - n;
    r = ratio_row(T, entering);
    if (r < 0) {
      s.status = LcpStatus::ray;
      break;
    }
    leaving = T.basis[std::size_t(r)];
    T.pivot(r, entering);
    ++s.pivots;
    if (leaving == T.z0()) {
      s.status = LcpStatus::solved;
      break;
    }
  }
  if (s.status != LcpStatus::solved) return;
  for (int i = 0; i < n; ++i) {
    const int b = T.basis[std::size_t(i)];
    const double v = std::max(T.at(i, T.rhs()), 0.0);
    if (b < n)
      s.w[std::size_t(b)] = v;
    else if (b < 2 * n)
      s.z[std::size_t(b - n)] = v, s.z_basic[std::size_t(b - n)] = true;
  }
  // Refine: solve the final basis directly (the tableau carries the round-
  // off of every pivot); keep the tableau's answer if that fails.
  LcpSolution refined = s;
  if (solve_basis(p, s.z_basic, refined)) {
    refined.pivots = s.pivots;
    s = refined;
  } else {
    for (int i = 0; i < n; ++i) {
      double w = p.q[std::size_t(i)];
      for (int j = 0; j < n; ++j) w += p.at(i, j) * s.z[std::size_t(j)];
      s.w[std::size_t(i)] = s.z_basic[std::size_t(i)] ? 0.0 : std::max(w, 0.0);
    }
  }
}

double lcp_residual(const LcpProblem& p, const LcpSolution& s) noexcept {
  double r = 0;
  for (int i = 0; i < p.n; ++i) {
    const double z = s.z[std::size_t(i)], w = s.w[std::size_t(i)];
    double mz = p.q[std::size_t(i)];
    for (int j = 0; j < p.n; ++j) mz += p.at(i, j) * s.z[std::size_t(j)];
    r = std::max({r, std::max(-z, 0.0), std::max(-w, 0.0), std::sqrt(std::abs(z * w)), std::abs(w - mz)});
  }
  return r;
}

}  // namespace telenano::physics
