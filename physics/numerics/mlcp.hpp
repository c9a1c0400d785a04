// Mixed linear complementarity problems with an invertible free block:
// find v (free) and z, w with
//   A v + B z + a = 0,
//   w = C v + D z + b,  z >= 0, w >= 0, z_i w_i = 0.
// This is one step of the contact dynamics (physics/pushing/push_simulator.cpp):
// v the new velocities, A the iteration matrix (masses and the implicit
// cantilever), z the contact impulses and friction slacks.
//
// Method: the Schur complement M = D - C A^-1 B, q = b - C A^-1 a is an LCP,
// solved by Lemke's method (physics/numerics/lcp.hpp) for its complementary
// basis; the values are then computed from the full (v, z_basic) system of
// that basis, equilibrated and iteratively refined, every condition checked
// and, where round-off blurred a tie, the basis repaired by single flips. Where A holds masses
// that differ by orders of magnitude (a 4e-15 kg particle against a tip of
// 9e-12 kg and a stiff cantilever), M and q carry large cancelling terms
// (an adhesion impulse over the particle's mass is a velocity of km/s
// while the stage moves at um/s); the full system does not form them, so
// velocities come out to ~1e-16 of their own size, not of those terms.
// The previous solution's basis is tried first (the warm start); where it
// does not verify, Lemke's method runs from z = 0 and (stages all) from the
// previous basis and with its cover in natural units (mlcp.cpp, full_lemke).
//
// Fixed capacity, no allocation, no exceptions.
#pragma once

#include <array>

#include "physics/numerics/lcp.hpp"

namespace telenano::physics {

inline constexpr int kMlcpMaxFree = 9;

// Leading blocks only are read; the storage is left uninitialised.
struct MlcpProblem {
  int nf = 0, n = 0;
  std::array<double, kMlcpMaxFree * kMlcpMaxFree> a_m;
  std::array<double, kMlcpMaxFree * kLcpMaxSize> b_m;
  std::array<double, kLcpMaxSize * kMlcpMaxFree> c_m;
  std::array<double, kLcpMaxSize * kLcpMaxSize> d_m;
  std::array<double, kMlcpMaxFree> a;
  std::array<double, kLcpMaxSize> b;
  // The natural size of each z_i and w_i (> 0; e.g. an impulse scale for a
  // contact impulse and its velocity's scale for its w): the pivoting
  // judges "positive" and "zero" in these units, since the unknowns mix
  // impulses (~1e-11 N s) and velocities (~1e-6 m/s).
  std::array<double, kLcpMaxSize> z_unit, w_unit;

  double& A(int i, int j) noexcept { return a_m[std::size_t(i * kMlcpMaxFree + j)]; }
  double& B(int i, int j) noexcept { return b_m[std::size_t(i * kLcpMaxSize + j)]; }
  double& C(int i, int j) noexcept { return c_m[std::size_t(i * kMlcpMaxFree + j)]; }
  double& D(int i, int j) noexcept { return d_m[std::size_t(i * kLcpMaxSize + j)]; }
  double A(int i, int j) const noexcept { return a_m[std::size_t(i * kMlcpMaxFree + j)]; }
  double B(int i, int j) const noexcept { return b_m[std::size_t(i * kLcpMaxSize + j)]; }
  double C(int i, int j) const noexcept { return c_m[std::size_t(i * kMlcpMaxFree + j)]; }
  double D(int i, int j) const noexcept { return d_m[std::size_t(i * kLcpMaxSize + j)]; }
};

struct MlcpSolution {
  std::array<double, kMlcpMaxFree> v{};
  LcpSolution lcp;       // z, w, the basis, status, pivots, warm
  bool refined = false;  // the values come from the full system of the basis (else from the Schur LCP)
};

// How far solve_mlcp goes: the previous basis and its repair; then Lemke's
// method on the full system; then on the Schur complement (values from it
// if its basis does not verify: refined = false). A caller with a search of
// its own stops earlier (status bad_input when the stages did not solve it).
enum class MlcpStages { warm, lemke, all };
void solve_mlcp(const MlcpProblem& problem, MlcpSolution& out, const MlcpSolution* previous = nullptr,
                MlcpStages stages = MlcpStages::all) noexcept;

// The regularised problem, where solve_mlcp's stages found no verified
// basis: D + eps L with L_ii = w_unit_i / z_unit_i (each row gains a
// compliance of eps of its unit per unit of its variable), eps from
// kMlcpRegularisation in turn until a basis verifies on the regularised
// problem, which is left in `problem`. The guarantee: for an M = D - C A^-1
// B that is copositive (a contact problem: A symmetric positive definite,
// B = -C^T, D copositive, docs/pushing.md Sec. 2), M + eps L is strictly
// copositive, so its LCP has a solution for every q and Lemke's method ends
// on one (Cottle, Pang & Stone 1992, Thm 3.8.5 and 4.4.9). Returns the eps
// that verified, 0 if none did (out as solve_mlcp left it).
inline constexpr std::array<double, 4> kMlcpRegularisation{1e-10, 1e-9, 1e-8, 1e-7};
double solve_mlcp_regularised(MlcpProblem& problem, MlcpSolution& out, const MlcpSolution* previous = nullptr) noexcept;

// The solution of one complementary basis (z_i basic where z_basic[i]),
// verified: true only if it satisfies every condition (for callers that
// enumerate the bases of a structured problem).
bool solve_mlcp_basis(const MlcpProblem& problem, const std::array<bool, kLcpMaxSize>& z_basic,
                      MlcpSolution& out) noexcept;

// max over the conditions' violations, each relative to the size of the
// terms in its row (tests): 0 for an exact solution.
double mlcp_residual(const MlcpProblem& problem, const MlcpSolution& s) noexcept;

}  // namespace telenano::physics
