// Linear complementarity problems, the per-step problem of the nonsmooth
// contact dynamics (physics/pushing/push_simulator.hpp): find z, w with
//   w = M z + q,  z >= 0,  w >= 0,  z_i w_i = 0 for every i.
//
// Solver: Lemke's complementary pivoting with the lexicographic ratio test
// (Cottle, Pang & Stone, The Linear Complementarity Problem, 1992, Sec. 4.4
// and 4.9), covering vector e = (1, ..., 1). Lexicographic pivoting cannot
// cycle, so the method stops after finitely many pivots, either with a
// solution or on a secondary ray; for a copositive-plus M with a feasible
// problem it always stops with a solution (Theorem 4.4.9), and for the
// Stewart-Trinkle / Anitescu-Potra frictional contact LCP it always stops
// with one (Anitescu & Potra, Nonlinear Dynamics 14, 1997: the time-stepping
// LCP is solvable for any configuration, friction coefficients and step,
// and Lemke's method processes it). A warm start tries the complementary
// basis of the previous solve first (one small linear solve) and accepts it
// only when it satisfies all conditions above; otherwise Lemke runs.
//
// Fixed capacity, no allocation, no exceptions: it runs inside step_push.
#pragma once

#include <array>
#include <cstdint>

namespace telenano::physics {

inline constexpr int kLcpMaxSize = 40;

// Only the leading n x n block and n entries are read; the storage is left
// uninitialised (a problem is rebuilt every step).
struct LcpProblem {
  int n = 0;
  std::array<double, kLcpMaxSize * kLcpMaxSize> m;  // row-major: m[i * kLcpMaxSize + j]
  std::array<double, kLcpMaxSize> q;
  double& at(int i, int j) noexcept { return m[std::size_t(i * kLcpMaxSize + j)]; }
  double at(int i, int j) const noexcept { return m[std::size_t(i * kLcpMaxSize + j)]; }
};

enum class LcpStatus : std::uint8_t {
  solved,        // z, w satisfy the conditions (to the tolerance)
  ray,           // Lemke stopped on a secondary ray (no solution found)
  pivot_limit,   // more pivots than the bound (round-off cycling)
  bad_input,     // n out of range or a non-finite entry
};

struct LcpSolution {
  std::array<double, kLcpMaxSize> z{}, w{};
  // Which of z_i (true) or w_i (false) is basic: the warm start of the next solve.
  std::array<bool, kLcpMaxSize> z_basic{};
  LcpStatus status = LcpStatus::bad_input;
  int pivots = 0;
  bool warm = false;  // the warm-start basis was accepted (no pivots)
};

// Solve (M, q). `previous` (may be null) is the solution of a neighbouring
// problem whose basis is tried first. Relative tolerance 1e-10 of the
// problem's scale on the sign conditions.
void solve_lcp(const LcpProblem& problem, LcpSolution& out, const LcpSolution* previous = nullptr) noexcept;

// max over i of the violations |min(z_i, 0)|, |min(w_i, 0)|, |z_i w_i|^(1/2)
// and |w - (M z + q)|_i: 0 for an exact solution (tests).
double lcp_residual(const LcpProblem& problem, const LcpSolution& s) noexcept;

}  // namespace telenano::physics
