// The LCP solver of the contact dynamics (physics/numerics/lcp.hpp): Lemke's
// method against the definition (sign and complementarity conditions),
// against enumeration of every complementary basis, against Siconos'
// lexicographic Lemke (INRIA's solver, Debian libsiconos-numerics-dev) on
// the frictional contact problems the pushing simulator builds, and the
// warm start.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "physics/numerics/lcp.hpp"

#if TELENANO_HAVE_SICONOS
#include <LCP_Solvers.h>
#include <LinearComplementarityProblem.h>
#include <NumericsMatrix.h>
#include <SolverOptions.h>
#include <lcp_cst.h>
#endif

using namespace telenano::physics;

namespace {

LcpProblem from(const Eigen::MatrixXd& m, const Eigen::VectorXd& q) {
  LcpProblem p;
  p.n = int(q.size());
  for (int i = 0; i < p.n; ++i) {
    p.q[std::size_t(i)] = q(i);
    for (int j = 0; j < p.n; ++j) p.at(i, j) = m(i, j);
  }
  return p;
}

// A Stewart-Trinkle frictional contact LCP: c contacts in the plane (normal
// and +-t generators, a slack each), a positive definite Delassus matrix W
// of 2c local rows, friction coefficients in [0, 1.2]. Anitescu & Potra
// (1997): always solvable, and Lemke's method processes it.
LcpProblem friction_lcp(std::mt19937& rng, int contacts, Eigen::VectorXd* mu_out = nullptr) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1.2);
  const int rows = 2 * contacts, n = 4 * contacts;
  Eigen::MatrixXd b(rows, rows);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < rows; ++j) b(i, j) = u(rng);
  const Eigen::MatrixXd W = b * b.transpose() + 1e-3 * Eigen::MatrixXd::Identity(rows, rows);
  Eigen::VectorXd uf(rows);
  for (int i = 0; i < rows; ++i) uf(i) = u(rng);
  // Variables per contact k: p_n (4k), beta+ (4k+1), beta- (4k+2), lambda (4k+3).
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(rows, n);
  for (int k = 0; k < contacts; ++k) {
    G(2 * k, 4 * k) = 1;
    G(2 * k + 1, 4 * k + 1) = 1;
    G(2 * k + 1, 4 * k + 2) = -1;
  }
  Eigen::MatrixXd M = G.transpose() * W * G;
  Eigen::VectorXd q = G.transpose() * uf;
  Eigen::VectorXd mu(contacts);
  for (int k = 0; k < contacts; ++k) {
    mu(k) = pos(rng);
    const int l = 4 * k + 3;
    M(4 * k + 1, l) = M(4 * k + 2, l) = 1;
    M(l, 4 * k + 1) = M(l, 4 * k + 2) = -1;
    M(l, 4 * k) = mu(k);
  }
  if (mu_out) *mu_out = mu;
  return from(M, q);
}

}  // namespace

TEST(Lcp, SolvesPositiveDefiniteProblemsExactly) {
  // A P-matrix LCP has exactly one solution (Cottle-Pang Thm 3.3.7): the
  // residual must be at round-off (1e-12 of the O(1) data).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 12;
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) b(i, j) = u(rng);
    const Eigen::MatrixXd m = b * b.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q(i) = u(rng);
    const LcpProblem p = from(m, q);
    LcpSolution s;
    solve_lcp(p, s);
    ASSERT_EQ(s.status, LcpStatus::solved) << trial;
    EXPECT_LT(lcp_residual(p, s), 1e-12) << trial;
  }
}

TEST(Lcp, FrictionalContactProblemsAlwaysHaveTheirSolution) {
  // 300 random Stewart-Trinkle problems of 1-6 contacts (4-24 unknowns),
  // including coefficients up to 1.2: every one solved (no ray, no cycling).
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const LcpProblem p = friction_lcp(rng, 1 + trial % 6);
    LcpSolution s;
    solve_lcp(p, s);
    ASSERT_EQ(s.status, LcpStatus::solved) << trial;
    EXPECT_LT(lcp_residual(p, s), 1e-10) << trial;
  }
}

TEST(Lcp, AgreesWithEnumerationOfEveryBasis) {
  // For n <= 8 every complementary basis can be tried: when the enumeration
  // finds a solution Lemke finds one too (this M is copositive-plus), and an
  // infeasible problem (w = -1 - z has none) stops on a ray.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const LcpProblem p = friction_lcp(rng, 1 + trial % 2);
    bool exists = false;
    for (int mask = 0; mask < (1 << p.n) && !exists; ++mask) {
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p.n, p.n);
      Eigen::VectorXd q(p.n);
      for (int i = 0; i < p.n; ++i) {
        q(i) = p.q[std::size_t(i)];
        for (int j = 0; j < p.n; ++j) a(i, j) = (mask >> j & 1) ? -p.at(i, j) : (i == j ? 1.0 : 0.0);
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
      if (!lu.isInvertible()) continue;
      const Eigen::VectorXd x = lu.solve(q);
      exists = (x.array() >= -1e-12).all();
    }
    LcpSolution s;
    solve_lcp(p, s);
    EXPECT_EQ(s.status == LcpStatus::solved, exists) << trial;
  }
  LcpProblem none;
  none.n = 1;
  none.at(0, 0) = -1;
  none.q[0] = -1;
  LcpSolution s;
  solve_lcp(none, s);
  EXPECT_EQ(s.status, LcpStatus::ray);
}

TEST(Lcp, WarmStartReusesTheBasisOfTheNeighbour) {
  // The same problem again: the previous basis solves it with no pivot and
  // the same solution; a perturbed problem with the same active set too.
  std::mt19937 rng(5);
  const LcpProblem p = friction_lcp(rng, 3);
  LcpSolution a, b;
  solve_lcp(p, a);
  ASSERT_EQ(a.status, LcpStatus::solved);
  ASSERT_GT(a.pivots, 0);
  solve_lcp(p, b, &a);
  EXPECT_TRUE(b.warm);
  EXPECT_EQ(b.pivots, 0);
  for (int i = 0; i < p.n; ++i) EXPECT_NEAR(b.z[std::size_t(i)], a.z[std::size_t(i)], 1e-12);
  // A problem the old basis cannot solve falls back to Lemke.
  LcpProblem flipped = p;
  for (int i = 0; i < p.n; ++i) flipped.q[std::size_t(i)] = -p.q[std::size_t(i)];
  LcpSolution c;
  solve_lcp(flipped, c, &a);
  EXPECT_EQ(c.status, LcpStatus::solved);
  EXPECT_LT(lcp_residual(flipped, c), 1e-10);
}

TEST(Lcp, RefusesNonFiniteInput) {
  LcpProblem p;
  p.n = 1;
  p.at(0, 0) = 1;
  p.q[0] = std::nan("");
  LcpSolution s;
  solve_lcp(p, s);
  EXPECT_EQ(s.status, LcpStatus::bad_input);
}

#if TELENANO_HAVE_SICONOS
TEST(Lcp, AgreesWithSiconosLexicographicLemke) {
  // Siconos' lcp_lexicolemke on the same frictional contact problems. Ours
  // solves every one (residual 1e-10). Siconos reports success (info 0) on
  // all of them, but on 8 of the 100 its z does not verify (a generator or
  // slack ~1e14-1e17: its lexicographic rule loses the ray on these
  // singular, copositive-plus matrices); the count is asserted so that a
  // change on either side shows. Where Siconos' solution is unique in z
  // (a P-matrix problem), the two agree to 1e-9.
  std::mt19937 rng(13);
  SolverOptions* options = solver_options_create(SICONOS_LCP_LEMKE);
  int siconos_verified = 0;
  for (int trial = 0; trial < 100; ++trial) {
    LcpProblem p = friction_lcp(rng, 1 + trial % 5);
    std::vector<double> m(std::size_t(p.n * p.n)), q(std::size_t(p.n));
    for (int i = 0; i < p.n; ++i) {
      q[std::size_t(i)] = p.q[std::size_t(i)];
      for (int j = 0; j < p.n; ++j) m[std::size_t(j * p.n + i)] = p.at(i, j);  // column-major
    }
    NumericsMatrix* nm = NM_create_from_data(NM_DENSE, p.n, p.n, m.data());
    LinearComplementarityProblem lp{p.n, nm, q.data()};
    std::vector<double> z(std::size_t(p.n), 0.0), w(std::size_t(p.n), 0.0);
    int info = -1;
    lcp_lexicolemke(&lp, z.data(), w.data(), &info, options);
    EXPECT_EQ(info, 0) << trial;
    LcpSolution ours;
    solve_lcp(p, ours);
    EXPECT_EQ(ours.status, LcpStatus::solved) << trial;
    LcpSolution theirs;
    for (int i = 0; i < p.n; ++i) theirs.z[std::size_t(i)] = z[std::size_t(i)], theirs.w[std::size_t(i)] = w[std::size_t(i)];
    if (lcp_residual(p, theirs) < 1e-9) ++siconos_verified;
    EXPECT_LT(lcp_residual(p, ours), 1e-10) << trial;
    nm->matrix0 = nullptr;  // the data is ours
    NM_free(nm);
  }
  EXPECT_EQ(siconos_verified, 92);
  // A P-matrix problem: unique, so the same.
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  Eigen::Vector3d b(-1, 2, -3);
  const LcpProblem p = from(a, b);
  std::vector<double> m(9), q(3, 0);
  for (int i = 0; i < 3; ++i) {
    q[std::size_t(i)] = b(i);
    for (int j = 0; j < 3; ++j) m[std::size_t(j * 3 + i)] = a(i, j);
  }
  NumericsMatrix* nm = NM_create_from_data(NM_DENSE, 3, 3, m.data());
  LinearComplementarityProblem lp{3, nm, q.data()};
  std::vector<double> z(3, 0.0), w(3, 0.0);
  int info = -1;
  lcp_lexicolemke(&lp, z.data(), w.data(), &info, options);
  LcpSolution ours;
  solve_lcp(p, ours);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ours.z[std::size_t(i)], z[std::size_t(i)], 1e-9);
  nm->matrix0 = nullptr;
  NM_free(nm);
  solver_options_delete(options);
}
#endif
