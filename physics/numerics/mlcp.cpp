// Mixed LCPs through their Schur complement and the full system of the
// basis (physics/numerics/mlcp.hpp).
#include "physics/numerics/mlcp.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::physics {

namespace {

constexpr int kFull = kMlcpMaxFree + kLcpMaxSize;

// A dense square system with LU (partial pivoting), its row and column
// equilibration kept so that solves take and return unscaled vectors.
struct Dense {
  int n = 0;
  std::array<double, kFull * kFull> k;   // the equilibrated matrix R K S
  std::array<double, kFull * kFull> lu;  // its factors
  std::array<double, kFull> row, col;    // R, S
  std::array<int, kFull> perm;
  double& at(int i, int j) noexcept { return k[std::size_t(i * kFull + j)]; }
  double& f(int i, int j) noexcept { return lu[std::size_t(i * kFull + j)]; }

  // Equilibration (rows, then columns, scaled by powers of two to a largest
  // entry in [1, 2): exact, no rounding), then LU. False when singular.
  bool factor() noexcept {
    for (int i = 0; i < n; ++i) {
      double big = 0;
      for (int j = 0; j < n; ++j) big = std::max(big, std::abs(at(i, j)));
      if (!(big > 0) || !std::isfinite(big)) return false;
      row[std::size_t(i)] = std::ldexp(1.0, -std::ilogb(big));
      for (int j = 0; j < n; ++j) at(i, j) *= row[std::size_t(i)];
    }
    for (int j = 0; j < n; ++j) {
      double big = 0;
      for (int i = 0; i < n; ++i) big = std::max(big, std::abs(at(i, j)));
      if (!(big > 0)) return false;
      col[std::size_t(j)] = std::ldexp(1.0, -std::ilogb(big));
      for (int i = 0; i < n; ++i) at(i, j) *= col[std::size_t(j)];
    }
    for (int i = 0; i < n; ++i) {
      perm[std::size_t(i)] = i;
      for (int j = 0; j < n; ++j) f(i, j) = at(i, j);
    }
    for (int c = 0; c < n; ++c) {
      int piv = c;
      for (int r = c + 1; r < n; ++r)
        if (std::abs(f(r, c)) > std::abs(f(piv, c))) piv = r;
      if (!(std::abs(f(piv, c)) > 1e-15)) return false;
      if (piv != c) {
        for (int j = 0; j < n; ++j) std::swap(f(piv, j), f(c, j));
        std::swap(perm[std::size_t(piv)], perm[std::size_t(c)]);
      }
      const double inv = 1.0 / f(c, c);
      for (int r = c + 1; r < n; ++r) {
        const double m = f(r, c) * inv;
        f(r, c) = m;
        if (m == 0.0) continue;
        for (int j = c + 1; j < n; ++j) f(r, j) -= m * f(c, j);
      }
    }
    return true;
  }

  // y = (R K S)^-1 r through the factors.
  void raw_solve(const std::array<double, kFull>& r, std::array<double, kFull>& y) noexcept {
    std::array<double, kFull> t;
    for (int i = 0; i < n; ++i) {
      double v = r[std::size_t(perm[std::size_t(i)])];
      for (int j = 0; j < i; ++j) v -= f(i, j) * t[std::size_t(j)];
      t[std::size_t(i)] = v;
    }
    for (int i = n - 1; i >= 0; --i) {
      double v = t[std::size_t(i)];
      for (int j = i + 1; j < n; ++j) v -= f(i, j) * y[std::size_t(j)];
      y[std::size_t(i)] = v / f(i, i);
    }
  }

  // y = K^-T e: with P (R K S) = L U, K^T = S^-1 U^T L^T P R^-1 (rows of
  // K^-1, for the lexicographic ratio test).
  void solve_transposed(const std::array<double, kFull>& e, std::array<double, kFull>& y) noexcept {
    std::array<double, kFull> t, u;
    for (int i = 0; i < n; ++i) {  // U^T t = S e
      double v = col[std::size_t(i)] * e[std::size_t(i)];
      for (int j = 0; j < i; ++j) v -= f(j, i) * t[std::size_t(j)];
      t[std::size_t(i)] = v / f(i, i);
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T s = t (unit diagonal)
      double v = t[std::size_t(i)];
      for (int j = i + 1; j < n; ++j) v -= f(j, i) * u[std::size_t(j)];
      u[std::size_t(i)] = v;
    }
    for (int i = 0; i < n; ++i) y[std::size_t(perm[std::size_t(i)])] = row[std::size_t(perm[std::size_t(i)])] * u[std::size_t(i)];
  }

  // x = K^-1 rhs, with one step of iterative refinement on R K S.
  void solve(const std::array<double, kFull>& rhs, std::array<double, kFull>& x) noexcept {
    std::array<double, kFull> r, y, dy, res;
    for (int i = 0; i < n; ++i) r[std::size_t(i)] = row[std::size_t(i)] * rhs[std::size_t(i)];
    raw_solve(r, y);
    for (int pass = 0; pass < 1; ++pass) {
      for (int i = 0; i < n; ++i) {
        double v = r[std::size_t(i)];
        for (int j = 0; j < n; ++j) v -= at(i, j) * y[std::size_t(j)];
        res[std::size_t(i)] = v;
      }
      raw_solve(res, dy);
      for (int i = 0; i < n; ++i) y[std::size_t(i)] += dy[std::size_t(i)];
    }
    for (int i = 0; i < n; ++i) x[std::size_t(i)] = col[std::size_t(i)] * y[std::size_t(i)];
  }
};

// w_i and the size of the terms it is the sum of.
void row_value(const MlcpProblem& p, int i, const std::array<double, kMlcpMaxFree>& v,
               const std::array<double, kLcpMaxSize>& z, double& w, double& size) {
  w = p.b[std::size_t(i)];
  size = std::abs(w);
  for (int j = 0; j < p.nf; ++j) {
    const double t = p.C(i, j) * v[std::size_t(j)];
    w += t, size += std::abs(t);
  }
  for (int j = 0; j < p.n; ++j) {
    const double t = p.D(i, j) * z[std::size_t(j)];
    w += t, size += std::abs(t);
  }
}

constexpr double kRelativeTolerance = 1e-10;  // of the terms a condition sums and of the variable's unit

// The values of a basis from the full system [A B_Z; C_Z D_ZZ] [v; z_Z] =
// -[a; b_Z], then every condition checked. Returns -1 when they all hold
// (and fills s), else the index whose condition is violated most (its z
// basic and negative, or its w nonbasic and negative), or -2 when the basis
// matrix is singular.
int basis_solution(const MlcpProblem& p, const std::array<bool, kLcpMaxSize>& z_basic, MlcpSolution& s,
                   std::array<bool, kLcpMaxSize>* violated = nullptr) noexcept {
  if (violated) violated->fill(false);
  std::array<int, kLcpMaxSize> idx{};
  int k = 0;
  for (int i = 0; i < p.n; ++i)
    if (z_basic[std::size_t(i)]) idx[std::size_t(k++)] = i;
  Dense d;
  d.n = p.nf + k;
  std::array<double, kFull> rhs, x;
  for (int r = 0; r < p.nf; ++r) {
    for (int c = 0; c < p.nf; ++c) d.at(r, c) = p.A(r, c);
    for (int j = 0; j < k; ++j) d.at(r, p.nf + j) = p.B(r, idx[std::size_t(j)]);
    rhs[std::size_t(r)] = -p.a[std::size_t(r)];
  }
  for (int i = 0; i < k; ++i) {
    const int row = idx[std::size_t(i)];
    for (int c = 0; c < p.nf; ++c) d.at(p.nf + i, c) = p.C(row, c);
    for (int j = 0; j < k; ++j) d.at(p.nf + i, p.nf + j) = p.D(row, idx[std::size_t(j)]);
    rhs[std::size_t(p.nf + i)] = -p.b[std::size_t(row)];
  }
  if (!d.factor()) return -2;
  d.solve(rhs, x);
  std::array<double, kMlcpMaxFree> v;
  std::array<double, kLcpMaxSize> z{};
  for (int j = 0; j < p.nf; ++j) v[std::size_t(j)] = x[std::size_t(j)];
  int worst = -1;
  double worst_violation = 1.0;  // in units of the tolerance
  for (int j = 0; j < k; ++j) {
    const double zj = x[std::size_t(p.nf + j)];
    if (!std::isfinite(zj)) return -2;
    const double tol = kRelativeTolerance * p.z_unit[std::size_t(idx[std::size_t(j)])];
    if (zj < -tol && violated) (*violated)[std::size_t(idx[std::size_t(j)])] = true;
    if (zj < -tol && -zj / tol > worst_violation) worst = idx[std::size_t(j)], worst_violation = -zj / tol;
    z[std::size_t(idx[std::size_t(j)])] = zj;
  }
  // The w of the basis' own values (a z within its tolerance below 0 is
  // set to 0 only after: clamped first, its coupling to the particle's
  // velocity, 1/m_a, would show in the w rows as a violation it is not).
  std::array<double, kLcpMaxSize> w{};
  for (int i = 0; i < p.n; ++i) {
    if (z_basic[std::size_t(i)]) continue;
    double wi = 0, size = 0;
    row_value(p, i, v, z, wi, size);
    if (!std::isfinite(wi)) return -2;
    const double tol = kRelativeTolerance * (size + p.w_unit[std::size_t(i)]);
    if (wi < -tol && violated) (*violated)[std::size_t(i)] = true;
    if (wi < -tol && -wi / tol > worst_violation) worst = i, worst_violation = -wi / tol;
    w[std::size_t(i)] = std::max(wi, 0.0);
  }
  if (worst >= 0) return worst;
  for (int i = 0; i < p.n; ++i) z[std::size_t(i)] = std::max(z[std::size_t(i)], 0.0);
  for (int j = 0; j < p.nf; ++j) s.v[std::size_t(j)] = v[std::size_t(j)];
  s.lcp.z = z;
  s.lcp.w = w;
  s.lcp.z_basic = z_basic;
  s.lcp.status = LcpStatus::solved;
  s.refined = true;
  return -1;
}

// From a basis that is nearly right (the previous step's, or Lemke's on the
// Schur complement, whose cancelling terms blur ties at the stage-speed
// scale), principal pivoting on the full system until it verifies: flip
// every violated index at once while that lowers their number (Judice &
// Pires' block principal pivoting), else the most violated one alone.
// Bounded; false if it does not converge.
bool repair(const MlcpProblem& p, std::array<bool, kLcpMaxSize> basis, MlcpSolution& s, int max_flips,
            int& flips) noexcept {
  std::array<bool, kLcpMaxSize> violated;
  int best = p.n + 1, stall = 0;
  for (flips = 0; flips <= max_flips; ++flips) {
    const int bad = basis_solution(p, basis, s, &violated);
    if (bad == -1) return true;
    if (bad < 0) return false;
    int count = 0;
    for (int i = 0; i < p.n; ++i) count += violated[std::size_t(i)] ? 1 : 0;
    if (count < best) {
      best = count, stall = 0;
      for (int i = 0; i < p.n; ++i)
        if (violated[std::size_t(i)]) basis[std::size_t(i)] = !basis[std::size_t(i)];
    } else {
      ++stall;
      basis[std::size_t(bad)] = !basis[std::size_t(bad)];
      if (stall > 3) best = p.n + 1;  // let block flips try again
    }
  }
  return false;
}

// Lemke's method on the full system (the revised form). The basis holds
// every v and n of {w_i, z_i, z0}; each pivot factors the basis matrix
// afresh, so that values never carry the round-off of the Schur
// complement's cancelling terms. In exact arithmetic its pivots are those
// of Lemke's method on the Schur complement LCP (eliminating v from the
// basis gives that tableau), with the lexicographic rule on the rows of
// the basis inverse times the starting basis' columns (the tableau's
// B^-1), so it terminates as that method does. Every comparison is made in
// the variables' natural units (z_unit, w_unit), since they mix impulses
// and velocities. Variable ids: i < n is w_i, n <= i < 2n is z_(i-n), 2n is z0.
//
// Where it starts (Cottle, Pang & Stone Sec. 4.4: Lemke's method on the
// principal pivot transform of a complementary basis, the covering vector
// d > 0 in that basis):
//   cold:     from z = 0 (every w basic), d_i = 1: the cover of the
//             method of before (z0 in the largest w unit);
//   natural:  from z = 0, d_i = w_unit_i (z0 dimensionless);
//   warm:     from the previous step's basis, d = each basic variable's
//             unit: its values start at the previous solution's scale, not
//             at that of z = 0 (velocities of the attractions over the
//             particle's mass, 10^12 of the stage's), so the ratio tests
//             along the path are not drowned in the cover.
// A start whose transform is not copositive-plus may end on a ray: the
// caller goes on to the next start.
enum class LemkeStart { cold, natural, warm };

LcpStatus full_lemke(const MlcpProblem& p, std::array<bool, kLcpMaxSize>& z_basic, int& pivots,
                     LemkeStart start = LemkeStart::cold) noexcept {
  const int n = p.n, nf = p.nf, z0 = 2 * n;
  std::array<int, kLcpMaxSize> basis{}, basis0{};
  for (int k = 0; k < n; ++k)
    basis[std::size_t(k)] = start == LemkeStart::warm && z_basic[std::size_t(k)] ? n + k : k;
  basis0 = basis;
  double z0_unit = start == LemkeStart::cold ? 0.0 : 1.0;
  if (start == LemkeStart::cold)
    for (int i = 0; i < n; ++i) z0_unit = std::max(z0_unit, p.w_unit[std::size_t(i)]);
  auto unit = [&](int id) {
    return id < n ? p.w_unit[std::size_t(id)] : id < 2 * n ? p.z_unit[std::size_t(id - n)] : z0_unit;
  };
  // Columns of [E1: A v + B z = -a; E2: w - C v - D z - d z0 = b] (d z0's
  // column is -B0 d over the starting basis B0).
  auto column_of = [&](int id, std::array<double, kFull>& c) {
    for (int r = 0; r < nf + n; ++r) c[std::size_t(r)] = 0.0;
    if (id < n) {
      c[std::size_t(nf + id)] = 1.0;
    } else {
      const int j = id - n;
      for (int r = 0; r < nf; ++r) c[std::size_t(r)] = p.B(r, j);
      for (int r = 0; r < n; ++r) c[std::size_t(nf + r)] = -p.D(r, j);
    }
  };
  std::array<double, kFull> cover{}, tmp;
  for (int k = 0; k < n; ++k) {
    const int id = basis0[std::size_t(k)];
    const double dk = start == LemkeStart::cold ? 1.0 : unit(id);
    column_of(id, tmp);
    for (int r = 0; r < nf + n; ++r) cover[std::size_t(r)] -= dk * tmp[std::size_t(r)];
  }
  auto column = [&](int id, std::array<double, kFull>& c) {
    if (id == z0)
      c = cover;
    else
      column_of(id, c);
  };
  std::array<double, kFull> rhs, x, d, c, e, lex, lex_best;
  for (int r = 0; r < nf; ++r) rhs[std::size_t(r)] = -p.a[std::size_t(r)];
  for (int r = 0; r < n; ++r) rhs[std::size_t(nf + r)] = p.b[std::size_t(r)];
  Dense m;
  m.n = nf + n;
  auto factor = [&]() {
    for (int r = 0; r < nf; ++r)
      for (int j = 0; j < nf; ++j) m.at(r, j) = p.A(r, j);
    for (int r = 0; r < n; ++r)
      for (int j = 0; j < nf; ++j) m.at(nf + r, j) = -p.C(r, j);
    for (int k = 0; k < n; ++k) {
      column(basis[std::size_t(k)], c);
      for (int r = 0; r < nf + n; ++r) m.at(r, nf + k) = c[std::size_t(r)];
    }
    return m.factor();
  };
  // Row k of the basis inverse on the starting basis' columns, in units of
  // (basic k) per (starting basic j), normalised by d'_k.
  auto lex_row = [&](int k, double dk, std::array<double, kFull>& out) {
    for (int i = 0; i < nf + n; ++i) e[std::size_t(i)] = i == nf + k ? 1.0 : 0.0;
    m.solve_transposed(e, out);
    const double u = unit(basis[std::size_t(k)]);
    if (start == LemkeStart::warm) {
      std::array<double, kFull> y = out;
      for (int j = 0; j < n; ++j) {
        const int id = basis0[std::size_t(j)];
        double v = 0;
        if (id < n) {
          v = y[std::size_t(nf + id)];
        } else {
          column_of(id, tmp);
          for (int r = 0; r < nf + n; ++r) v += y[std::size_t(r)] * tmp[std::size_t(r)];
        }
        out[std::size_t(nf + j)] = v * unit(id) / u / dk;
      }
      return;
    }
    for (int j = 0; j < n; ++j) out[std::size_t(nf + j)] *= p.w_unit[std::size_t(j)] / u / dk;
  };
  pivots = 0;
  if (!factor()) return LcpStatus::bad_input;
  m.solve(rhs, x);
  // The starting basis' values: all >= 0 solves it; else z0 enters at the
  // most negative in units of d (ties: the largest index, the
  // lexicographic choice for B = I).
  auto cover_unit = [&](int k) { return start == LemkeStart::cold ? 1.0 : unit(basis[std::size_t(k)]); };
  auto start_value = [&](int k) {
    return x[std::size_t(nf + k)] / (start == LemkeStart::cold ? p.w_unit[std::size_t(k)] : cover_unit(k));
  };
  int r = -1;
  for (int k = 0; k < n; ++k) {
    const double wk = start_value(k);
    if (wk < -1e-12 && (r < 0 || wk <= start_value(r))) r = k;
  }
  if (r < 0) {
    z_basic.fill(false);
    for (int k = 0; k < n; ++k)
      if (basis[std::size_t(k)] >= n) z_basic[std::size_t(basis[std::size_t(k)] - n)] = true;
    return LcpStatus::solved;
  }
  int leaving = basis[std::size_t(r)];
  basis[std::size_t(r)] = z0;
  ++pivots;
  const int max_pivots = 50 * n + 50;
  while (pivots < max_pivots) {
    const int entering = leaving < n ? leaving + n : leaving - n;
    if (!factor()) return LcpStatus::bad_input;
    m.solve(rhs, x);
    column(entering, c);
    m.solve(c, d);
    const double ue = unit(entering);
    int best = -1;
    double best_ratio = 0, best_d = 0;
    for (int k = 0; k < n; ++k) {
      const double uk = unit(basis[std::size_t(k)]);
      const double dk = d[std::size_t(nf + k)] * ue / uk;  // dimensionless
      if (!(dk > 1e-9)) continue;
      const double ratio = std::max(x[std::size_t(nf + k)] / uk, 0.0) / dk;
      if (best >= 0) {
        const double tie = 1e-9 * std::max(ratio, best_ratio) + 1e-14;
        if (ratio > best_ratio + tie) continue;
        if (ratio >= best_ratio - tie) {
          // A tie: z0 leaves first, else the lexicographic rule.
          if (basis[std::size_t(best)] == z0) continue;
          if (basis[std::size_t(k)] != z0) {
            lex_row(k, dk, lex);
            bool smaller = false;
            for (int j = 0; j < n; ++j) {
              const double a = lex[std::size_t(nf + j)], b = lex_best[std::size_t(nf + j)];
              const double jt = 1e-9 * (std::abs(a) + std::abs(b)) + 1e-14;
              if (a < b - jt) {
                smaller = true;
                break;
              }
              if (a > b + jt) break;
            }
            if (!smaller) continue;
            lex_best = lex;
            best = k, best_ratio = ratio, best_d = dk;
            continue;
          }
        }
      }
      best = k, best_ratio = ratio, best_d = dk;
      lex_row(k, dk, lex_best);
    }
    (void)best_d;
    if (best < 0) return LcpStatus::ray;
    leaving = basis[std::size_t(best)];
    basis[std::size_t(best)] = entering;
    ++pivots;
    if (leaving == z0) {
      z_basic.fill(false);
      for (int k = 0; k < n; ++k)
        if (basis[std::size_t(k)] >= n && basis[std::size_t(k)] < 2 * n) z_basic[std::size_t(basis[std::size_t(k)] - n)] = true;
      return LcpStatus::solved;
    }
  }
  return LcpStatus::pivot_limit;
}

// Lemke's method on the Schur complement of (A, a) for a basis: M = D -
// C A^-1 B, q = b - C A^-1 a, symmetrically scaled. Fills `ls` (scaled
// values) and X = A^-1 B, y = A^-1 a, sc for the caller.
struct Schur {
  std::array<double, kMlcpMaxFree * kLcpMaxSize> X;
  std::array<double, kMlcpMaxFree> y;
  std::array<double, kLcpMaxSize> sc;
  LcpSolution ls;
};

bool schur_lemke(const MlcpProblem& p, const std::array<double, kMlcpMaxFree * kMlcpMaxFree>& a_m,
                 const std::array<double, kMlcpMaxFree>& a, Schur& out) noexcept {
  Dense af;
  af.n = p.nf;
  for (int i = 0; i < p.nf; ++i)
    for (int j = 0; j < p.nf; ++j) af.at(i, j) = a_m[std::size_t(i * kMlcpMaxFree + j)];
  if (!af.factor()) return false;
  std::array<double, kFull> col, res;
  for (int j = 0; j < p.n; ++j) {
    for (int i = 0; i < p.nf; ++i) col[std::size_t(i)] = p.B(i, j);
    af.solve(col, res);
    for (int i = 0; i < p.nf; ++i) out.X[std::size_t(i * kLcpMaxSize + j)] = res[std::size_t(i)];
  }
  for (int i = 0; i < p.nf; ++i) col[std::size_t(i)] = a[std::size_t(i)];
  af.solve(col, res);
  for (int i = 0; i < p.nf; ++i) out.y[std::size_t(i)] = res[std::size_t(i)];
  LcpProblem lcp;
  lcp.n = p.n;
  for (int i = 0; i < p.n; ++i) {
    double qi = p.b[std::size_t(i)];
    for (int k = 0; k < p.nf; ++k) qi -= p.C(i, k) * out.y[std::size_t(k)];
    lcp.q[std::size_t(i)] = qi;
    for (int j = 0; j < p.n; ++j) {
      double mij = p.D(i, j);
      for (int k = 0; k < p.nf; ++k) mij -= p.C(i, k) * out.X[std::size_t(k * kLcpMaxSize + j)];
      lcp.at(i, j) = mij;
    }
  }
  // Symmetric diagonal scaling D M D (it keeps copositivity) to the
  // variables' units: z_i in z_unit_i, w_i in w_unit_i (the products are
  // the same).
  for (int i = 0; i < p.n; ++i) out.sc[std::size_t(i)] = std::sqrt(p.z_unit[std::size_t(i)] / p.w_unit[std::size_t(i)]);
  for (int i = 0; i < p.n; ++i) {
    lcp.q[std::size_t(i)] *= out.sc[std::size_t(i)];
    for (int j = 0; j < p.n; ++j) lcp.at(i, j) *= out.sc[std::size_t(i)] * out.sc[std::size_t(j)];
  }
  solve_lcp(lcp, out.ls, nullptr);
  return out.ls.status == LcpStatus::solved;
}

}  // namespace

void solve_mlcp(const MlcpProblem& p, MlcpSolution& s, const MlcpSolution* previous, MlcpStages stages) noexcept {
  std::array<bool, kLcpMaxSize> warm_basis{};
  const bool have_warm = previous && previous->lcp.status == LcpStatus::solved;
  if (have_warm) warm_basis = previous->lcp.z_basic;
  s.lcp.status = LcpStatus::bad_input;
  s.lcp.pivots = 0;
  s.lcp.warm = false;
  s.refined = false;
  if (p.nf < 1 || p.nf > kMlcpMaxFree || p.n < 0 || p.n > kLcpMaxSize) return;
  // 1. The previous solution's basis, verified on the full system (and
  //    repaired by a few flips: most steps change no contact's state).
  int flips = 0;
  if (have_warm && repair(p, warm_basis, s, 3, flips)) {
    s.lcp.warm = true;
    s.lcp.pivots = flips;
    return;
  }
  if (stages == MlcpStages::warm) return;
  // 2. Lemke's method on the full system, its basis verified (and, where
  //    round-off blurred a tie, repaired).
  std::array<bool, kLcpMaxSize> basis{};
  int pivots = 0;
  if (full_lemke(p, basis, pivots) == LcpStatus::solved && repair(p, basis, s, p.n, flips)) {
    s.lcp.pivots = pivots + flips;
    return;
  }
  // 2b. (stages all) Lemke from the previous basis, then from z = 0 with
  //     the cover in natural units (full_lemke's starts).
  if (stages == MlcpStages::all) {
    int more = 0;
    for (const LemkeStart start : {LemkeStart::warm, LemkeStart::natural}) {
      if (start == LemkeStart::warm && !have_warm) continue;
      basis = warm_basis;
      const LcpStatus st = full_lemke(p, basis, more, start);
      pivots += more;
      if (st == LcpStatus::solved && repair(p, basis, s, p.n, flips)) {
        s.lcp.pivots = pivots + flips;
        return;
      }
    }
  }
  if (stages == MlcpStages::lemke) {
    s.lcp.z_basic = warm_basis;  // the caller's search starts from the previous basis
    s.lcp.status = LcpStatus::bad_input;
    s.lcp.pivots = pivots;
    return;
  }
  Schur schur;
  // 3. Lemke on the Schur complement of the problem itself.
  if (!schur_lemke(p, p.a_m, p.a, schur)) {
    s.lcp.status = schur.ls.status;
    s.lcp.pivots = pivots + schur.ls.pivots;
    return;
  }
  pivots += schur.ls.pivots;
  if (repair(p, schur.ls.z_basic, s, p.n, flips)) {
    s.lcp.pivots = pivots + flips;
    return;
  }
  // 4. The full system of its basis did not verify (round-off in M, q):
  //    keep the Schur complement's values.
  for (int i = 0; i < p.n; ++i) {
    s.lcp.z[std::size_t(i)] = schur.sc[std::size_t(i)] * schur.ls.z[std::size_t(i)];
    s.lcp.w[std::size_t(i)] = schur.ls.w[std::size_t(i)] / schur.sc[std::size_t(i)];
  }
  for (int i = 0; i < p.nf; ++i) {
    double v = -schur.y[std::size_t(i)];
    for (int j = 0; j < p.n; ++j) v -= schur.X[std::size_t(i * kLcpMaxSize + j)] * s.lcp.z[std::size_t(j)];
    s.v[std::size_t(i)] = v;
  }
  s.lcp.z_basic = schur.ls.z_basic;
  s.lcp.status = LcpStatus::solved;
  s.lcp.pivots = pivots;
  s.refined = false;
}

double solve_mlcp_regularised(MlcpProblem& p, MlcpSolution& s, const MlcpSolution* previous) noexcept {
  if (p.nf < 1 || p.nf > kMlcpMaxFree || p.n < 0 || p.n > kLcpMaxSize) return 0.0;
  double eps_now = 0;
  int pivots = 0;
  for (const double eps : kMlcpRegularisation) {
    for (int i = 0; i < p.n; ++i) p.D(i, i) += (eps - eps_now) * p.w_unit[std::size_t(i)] / p.z_unit[std::size_t(i)];
    eps_now = eps;
    solve_mlcp(p, s, previous);
    pivots += s.lcp.pivots;
    s.lcp.pivots = pivots;
    if (s.lcp.status == LcpStatus::solved && s.refined) return eps;
  }
  return 0.0;
}

bool solve_mlcp_basis(const MlcpProblem& p, const std::array<bool, kLcpMaxSize>& z_basic, MlcpSolution& s) noexcept {
  if (p.nf < 1 || p.nf > kMlcpMaxFree || p.n < 0 || p.n > kLcpMaxSize) return false;
  return basis_solution(p, z_basic, s) == -1;
}

double mlcp_residual(const MlcpProblem& p, const MlcpSolution& s) noexcept {
  double worst = 0;
  for (int i = 0; i < p.nf; ++i) {
    double r = p.a[std::size_t(i)], size = std::abs(r);
    for (int j = 0; j < p.nf; ++j) {
      const double t = p.A(i, j) * s.v[std::size_t(j)];
      r += t, size += std::abs(t);
    }
    for (int j = 0; j < p.n; ++j) {
      const double t = p.B(i, j) * s.lcp.z[std::size_t(j)];
      r += t, size += std::abs(t);
    }
    worst = std::max(worst, size > 0 ? std::abs(r) / size : 0.0);
  }
  for (int i = 0; i < p.n; ++i) {
    double w = 0, size = 0;
    row_value(p, i, s.v, s.lcp.z, w, size);
    const double z = s.lcp.z[std::size_t(i)];
    const double scale = size > 0 ? size : 1.0;
    worst = std::max({worst, std::max(-w, 0.0) / scale, std::abs(w - s.lcp.w[std::size_t(i)]) / scale});
    if (z > 0 && w > 0) worst = std::max(worst, std::min(z, w) / std::max(z, w));  // complementarity
    if (z < 0) worst = std::max(worst, 1.0);
  }
  return worst;
}

}  // namespace telenano::physics
