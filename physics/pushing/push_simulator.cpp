// The pushing simulator: Moreau-Jean time stepping of the nonsmooth contact
// dynamics, one Stewart-Trinkle LCP per step (physics/pushing/push_simulator.hpp;
// derivations in docs/pushing.md Sec. 2).
//
// [SECTION] geometry of the two contacts
// [SECTION] one Moreau-Jean step (free motion, contact LCP, update)
// [SECTION] bookkeeping (friction memory, shear point)
// [SECTION] step control (quasi-static steps, slip events)
// [SECTION] public API
#include "physics/pushing/push_simulator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace telenano::physics {

namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

constexpr double kGravity_m_per_s2 = 9.81;
constexpr int kSpatialGenerators = 8;         // facets of each friction pyramid in 3-D
constexpr double kClosedGap_m = 1e-12;        // a contact this close carries its attraction A
constexpr int kEventStepsPerPeriod = 32;      // slip events resolve the tip's period
constexpr double kEventTheta = 0.55;          // theta of the event steps (0.5: no numerical damping)
constexpr int kMaxEventSteps = 4 * kEventStepsPerPeriod;
constexpr double kSlipSpeedTolerance = 1e-6;  // of V: a contact slower than this sticks

// Local contact rows (velocity level): the tip contact (normal, t1, t2), the
// substrate contact (normal, e_s, e_l), the rolling rate (about e_s, e_l)
// and the pivoting rate (about e_z).
enum Row { kTipN = 0, kTipT1, kTipT2, kSubN, kSubS, kSubL, kRollS, kRollL, kSpin, kRows };
// Generalized velocity: tip (0-2), particle (3-5), angular velocity (6-8).

// ---------------------------------------------------------------------------
// [SECTION] geometry of the two contacts

struct Geometry {
  double r_bottom = 0, r_tip = 0;  // body radius toward the substrate and toward the tip
  double gap_substrate_m = 0, gap_tip_m = 0;  // separation beyond a0
  Vec3 n{1, 0, 0}, t1{0, 0, 1}, t2{0, -1, 0};  // tip contact: normal (particle -> tip) and tangents
};

// Body-frame radius R_a (1 + eps ((d.b1)^2 - (d.b2)^2)) along the push-frame
// direction d: b1, b2 the body axes that start along e_s and e_z, so that a
// rotation theta in the (s, z) plane gives R_a (1 + eps cos 2(phi - theta)).
double body_radius(const PushModel& m, const Eigen::Quaterniond& q, const Vec3& d) noexcept {
  if (!(m.out_of_roundness > 0)) return m.particle_radius_m;
  const Vec3 b = q.conjugate() * d;
  return m.particle_radius_m * (1.0 + m.out_of_roundness * (b.x() * b.x() - b.z() * b.z()));
}

Geometry geometry(const PushModel& m, const PushState& s) noexcept {
  Geometry g;
  g.r_bottom = body_radius(m, s.orientation, Vec3(0, 0, -1));
  g.gap_substrate_m = s.particle_m.z() - g.r_bottom - m.substrate.forces.a0_m;
  const Vec3 d = s.tip_rest_m + s.tip_m - s.particle_m;
  const double dist = d.norm();
  g.n = dist > 0 ? Vec3(d / dist) : Vec3(1, 0, 0);
  g.r_tip = body_radius(m, s.orientation, g.n);
  g.gap_tip_m = dist - g.r_tip - m.tip_radius_m - m.tip.forces.a0_m;
  // t2 = n x e_z / |.| (= -e_l in the plane), t1 = t2 x n (= -sin b e_s + cos b e_z).
  Vec3 side = g.n.cross(Vec3(0, 0, 1));
  if (side.norm() < 1e-9) side = Vec3(0, -1, 0);
  g.t2 = side.normalized();
  g.t1 = g.t2.cross(g.n);
  return g;
}

// The normal force outside the LCP: the attraction A while closed, the
// non-contact law beyond (continuous: F(a0) = -A).
double external_normal_N(const PushContact& c, double gap_m) noexcept {
  return gap_m <= kClosedGap_m ? -c.adhesion_N : c.normal_force_N(c.forces.a0_m + gap_m);
}

// ---------------------------------------------------------------------------
// [SECTION] one Moreau-Jean step

struct Cone {
  int normal = 0;      // LCP variable of the normal reaction it is bounded by
  int rows[2] = {0, 0};
  int dims = 1;        // tangential dimension (1 or 2)
  int generators = 2;  // pyramid facets
  int first = 0;       // first generator variable; the slack follows them
  double mu = 0;       // |f| <= mu P (a length / R_a for rolling and pivoting)
  double stiffness = 0;            // the elastic spring in series with the slider (0: rigid)
  double f_prev[2] = {0.0, 0.0};   // its force at the step start, local axes
};

struct StepResult {
  bool solved = false;
  double slip_tip_m = 0, slip_substrate_m = 0, slip_rolling_rad = 0;  // this step
  bool tip_slipping = false, substrate_slipping = false, rolling_slipping = false;
  double tip_gap_change_m = 0;
  double mu_tip = 0, mu_substrate = 0, mu_rolling_m = 0;
};

double weakened_mu(const PushContact& c, const FrictionHistory& h, double d_c) noexcept {
  if (h.sticking || !(c.mu_static > c.mu_kinetic)) return h.sticking ? c.mu_static : c.mu_kinetic;
  if (h.slip_since_stick >= d_c) return c.mu_kinetic;
  return c.mu_kinetic + (c.mu_static - c.mu_kinetic) * (1.0 - h.slip_since_stick / d_c);
}

// Every basis of a planar problem (normals 0 and 1, 1-D cones with
// generators first, first + 1 and the slack after them), nearest to the
// previous basis first, until one verifies. Complete: with the slack's
// regularisation every solution of the LCP has, per cone, one of the five
// patterns {}, {+}, {-}, {+, slack}, {-, slack} (two generators basic
// together have the same forces as their difference alone).
void enumerate_planar_modes(const MlcpProblem& P, const std::array<Cone, 4>& cones, int ncones,
                            MlcpSolution& s) noexcept {
  const std::array<bool, kLcpMaxSize> previous = s.lcp.z_basic;  // untouched by a failed solve
  int combos = 4;
  for (int k = 0; k < ncones; ++k) combos *= 5;
  auto basis_of = [&](int code, std::array<bool, kLcpMaxSize>& b) {
    b.fill(false);
    b[0] = (code & 1) != 0;
    b[1] = (code & 2) != 0;
    code >>= 2;
    for (int k = 0; k < ncones; ++k, code /= 5) {
      const int f = cones[std::size_t(k)].first, pattern = code % 5;
      if (pattern == 1 || pattern == 3) b[std::size_t(f)] = true;
      if (pattern == 2 || pattern == 4) b[std::size_t(f + 1)] = true;
      if (pattern >= 3) b[std::size_t(f + 2)] = true;
    }
  };
  std::array<bool, kLcpMaxSize> b;
  int tried = 0;
  for (int distance = 0; distance <= P.n; ++distance)
    for (int code = 0; code < combos; ++code) {
      basis_of(code, b);
      int dist = 0;
      for (int i = 0; i < P.n; ++i) dist += b[std::size_t(i)] != previous[std::size_t(i)] ? 1 : 0;
      if (dist != distance) continue;
      ++tried;
      if (solve_mlcp_basis(P, b, s)) {
        s.lcp.pivots = tried;
        return;
      }
    }
  s.lcp.status = LcpStatus::ray;  // no basis verified (not expected: docs/pushing.md Sec. 2)
  s.lcp.pivots = tried;
}

// One step of length h with the stage at velocity V, theta-method on the
// smooth forces (the cantilever spring and damping, implicit; the
// attractions and gravity, explicit), contact impulses from the LCP.
void moreau_jean_step(const PushModel& m, PushState& s, double h, double theta, double V, StepResult& out) noexcept {
  out = StepResult{};
  const bool planar = s.frame.planar && !m.options.spatial;
  const bool rotates = !m.options.lock_rotation;
  const Geometry g = geometry(m, s);

  // Free motion. Tip: (m + h theta b + h^2 theta^2 K) v' = m v - h K u
  // - h^2 theta (1 - theta) K v - h (1 - theta) b v + h F (the iteration
  // matrix A and the right-hand side -a of the MLCP).
  const Eigen::Matrix3d& K = s.frame.stiffness_N_per_m;
  const double mc = m.mass_kg, b = m.damping_N_s_per_m;
  const Eigen::Matrix3d w_tip = (mc + h * theta * b) * Eigen::Matrix3d::Identity() + h * h * theta * theta * K;
  const double fn_tip = external_normal_N(m.tip, g.gap_tip_m);
  const double fn_sub = external_normal_N(m.substrate, g.gap_substrate_m);
  const Vec3& u = s.tip_m;
  const Vec3& vu = s.tip_velocity_m_per_s;
  const Vec3 rhs_tip = mc * vu - h * (K * u) - h * h * theta * (1.0 - theta) * (K * vu) - h * (1.0 - theta) * b * vu +
                       h * fn_tip * g.n;
  // The rotation is carried as R_a omega (a surface speed) and moments as
  // moment / R_a, so that every velocity is in m/s and every impulse in N s
  // (the system stays well scaled).
  const double ra = m.particle_radius_m;
  const double ma = m.particle_mass_kg, i0 = m.particle_inertia_kg_m2 / (ra * ra);
  const Vec3 f_particle = -fn_tip * g.n + Vec3(0, 0, fn_sub - ma * kGravity_m_per_s2);
  Vec9 rhs = Vec9::Zero();
  rhs.segment<3>(0) = rhs_tip;
  rhs.segment<3>(3) = ma * s.particle_velocity_m_per_s + h * f_particle;
  Mat9 A = Mat9::Zero();
  A.block<3, 3>(0, 0) = w_tip;
  A.block<3, 3>(3, 3) = ma * Eigen::Matrix3d::Identity();
  if (rotates) {
    A.block<3, 3>(6, 6) = i0 * Eigen::Matrix3d::Identity();
    rhs.segment<3>(6) = i0 * ra * s.angular_velocity_rad_per_s;
  }
  // Pinned coordinates (the lateral ones of a planar push, the rotation of
  // a locked particle) keep v = 0.
  std::array<bool, 9> pinned{};
  if (planar)
    for (int i : {1, 4, 6, 8}) pinned[std::size_t(i)] = true;
  if (!rotates)
    for (int i : {6, 7, 8}) pinned[std::size_t(i)] = true;
  for (int i = 0; i < 9; ++i)
    if (pinned[std::size_t(i)]) {
      A.row(i).setZero();
      A.col(i).setZero();
      A(i, i) = 1.0;
      rhs(i) = 0;
    }

  // Contact Jacobian H (local rows x DOF) and the constant terms.
  Mat9 H = Mat9::Zero();
  Vec9 bias = Vec9::Zero();
  const Vec3 rp = g.r_tip * g.n;  // contact point from the particle centre
  auto tip_row = [&](int r, const Vec3& dir) {
    H.block<1, 3>(r, 0) = dir.transpose();
    H.block<1, 3>(r, 3) = -dir.transpose();
    if (r != kTipN) H.block<1, 3>(r, 6) = -rp.cross(dir).transpose() / ra;
  };
  tip_row(kTipN, g.n);
  tip_row(kTipT1, g.t1);
  tip_row(kTipT2, g.t2);
  H(kSubN, 5) = 1.0;
  H(kSubS, 3) = 1.0, H(kSubS, 7) = -g.r_bottom / ra, bias(kSubS) = -V;
  H(kSubL, 4) = 1.0, H(kSubL, 6) = g.r_bottom / ra;
  H(kRollS, 6) = 1.0;
  H(kRollL, 7) = 1.0;
  H(kSpin, 8) = 1.0;
  for (int i = 0; i < 9; ++i)
    if (pinned[std::size_t(i)]) H.col(i).setZero();

  // Friction coefficients of this step (explicit in the contacts' memory).
  const double p_sub_prev = std::max(s.forces.substrate_load_N, 0.0);
  const double a_sub = m.substrate.contact_radius_m(std::max(p_sub_prev, m.substrate.adhesion_N));
  const double dc_sub = m.weakening_distance_m(m.substrate, std::max(p_sub_prev, m.substrate.adhesion_N));
  const double dc_tip = m.weakening_distance_m(m.tip, std::max(s.forces.tip_load_N, m.tip.adhesion_N));
  out.mu_tip = weakened_mu(m.tip, s.tip, dc_tip);
  out.mu_substrate = weakened_mu(m.substrate, s.substrate, dc_sub);
  out.mu_rolling_m = m.rolling_fraction * a_sub;

  // The LCP: normals 0 (tip) and 1 (substrate), then each cone's generators
  // and its slack (Stewart-Trinkle).
  std::array<Cone, 4> cones{};
  int ncones = 0, nz = 2;
  auto add_cone = [&](int normal, int r0, int r1, double mu, double stiffness, double f0, double f1) {
    Cone& c = cones[std::size_t(ncones++)];
    c.normal = normal;
    c.rows[0] = r0, c.rows[1] = r1;
    c.dims = planar || r1 < 0 ? 1 : 2;
    c.generators = c.dims == 1 ? 2 : kSpatialGenerators;
    c.first = nz;
    c.mu = mu;
    c.stiffness = stiffness;
    c.f_prev[0] = f0, c.f_prev[1] = c.dims == 2 ? f1 : 0.0;
    nz += c.generators + 1;
  };
  // The contact springs at the step start (Mindlin, tilting, twisting; in
  // the R_a-scaled units for the rotations) and their forces then.
  const double d_tip = -g.gap_tip_m, d_sub = -g.gap_substrate_m;
  const Vec3& ft = s.tip.force;
  add_cone(0, kTipT1, planar ? -1 : kTipT2, out.mu_tip, m.tip.tangential_stiffness_N_per_m(d_tip), ft.dot(g.t1),
           ft.dot(g.t2));
  const Vec3& fs = s.substrate.force;
  add_cone(1, kSubS, planar ? -1 : kSubL, out.mu_substrate, m.substrate.tangential_stiffness_N_per_m(d_sub), fs.x(),
           fs.y());
  if (rotates) {
    // Rolling about e_l (the plane's rotation) first, so that its first
    // generator is the planar one.
    const Vec3& mr = s.rolling.force;
    add_cone(1, kRollL, planar ? -1 : kRollS, out.mu_rolling_m / ra,
             m.substrate.tilting_stiffness_N_m_per_rad(d_sub) / (ra * ra), mr.y() / ra, mr.x() / ra);
    if (!planar)
      add_cone(1, kSpin, -1, 3.0 * std::numbers::pi / 16.0 * out.mu_substrate * a_sub / ra,
               m.substrate.twisting_stiffness_N_m_per_rad(d_sub) / (ra * ra), mr.z() / ra, 0.0);
  }
  // G: LCP variables -> local impulses.
  Eigen::Matrix<double, kRows, kLcpMaxSize> G = Eigen::Matrix<double, kRows, kLcpMaxSize>::Zero();
  G(kTipN, 0) = 1.0;
  G(kSubN, 1) = 1.0;
  for (int k = 0; k < ncones; ++k) {
    const Cone& c = cones[std::size_t(k)];
    for (int j = 0; j < c.generators; ++j) {
      if (c.dims == 1) {
        G(c.rows[0], c.first + j) = j == 0 ? 1.0 : -1.0;
      } else {
        const double psi = 2.0 * std::numbers::pi * double(j) / double(c.generators);
        G(c.rows[0], c.first + j) = std::cos(psi);
        G(c.rows[1], c.first + j) = std::sin(psi);
      }
    }
  }
  // The MLCP: A v - H^T G z = rhs; w = G^T (H v + bias) + gaps / h + the
  // slack couplings (generator rows +lambda, slack rows mu p_n - sum beta).
  const auto Gn = G.leftCols(nz);
  // Only the free coordinates enter the MLCP (5 for a planar push, 9 in 3-D).
  std::array<int, 9> dof{};
  int nf = 0;
  for (int i = 0; i < 9; ++i)
    if (!pinned[std::size_t(i)]) dof[std::size_t(nf++)] = i;
  MlcpProblem P;
  P.nf = nf;
  P.n = nz;
  const Eigen::Matrix<double, 9, Eigen::Dynamic, 0, 9, kLcpMaxSize> HtG = H.transpose() * Gn;
  for (int a = 0; a < nf; ++a) {
    const int i = dof[std::size_t(a)];
    for (int c = 0; c < nf; ++c) P.A(a, c) = A(i, dof[std::size_t(c)]);
    P.a[std::size_t(a)] = -rhs(i);
    // The momentum part scales with the mass, the impulse of the external forces does not.
    for (int j = 0; j < nz; ++j) {
      P.B(a, j) = -HtG(i, j);
      P.C(j, a) = HtG(i, j);
    }
  }
  // Natural units: impulses of the attractions over the step, velocities of
  // the stage (or 1 nm/s).
  const double impulse_unit = h * (m.substrate.adhesion_N + m.tip.adhesion_N);
  const double velocity_unit = std::max(std::abs(V), 1e-9);
  for (int i = 0; i < nz; ++i) P.z_unit[std::size_t(i)] = impulse_unit, P.w_unit[std::size_t(i)] = velocity_unit;
  for (int k = 0; k < ncones; ++k) {
    const int slack = cones[std::size_t(k)].first + cones[std::size_t(k)].generators;
    P.z_unit[std::size_t(slack)] = velocity_unit, P.w_unit[std::size_t(slack)] = impulse_unit;
  }
  for (int i = 0; i < nz; ++i) {
    double bi = 0;
    for (int r = 0; r < kRows; ++r) bi += Gn(r, i) * bias(r);
    P.b[std::size_t(i)] = bi;
    for (int j = 0; j < nz; ++j) P.D(i, j) = 0.0;
  }
  // Normal rows: an open contact lands rigidly (g + h u_n >= 0); a closed
  // one is the Hertz spring linearised at its overlap, P' = P(delta) + k_n
  // (delta' - delta) >= 0 (its stiffness kept at least that of the contact
  // at rest, P = A, so that a touch-down does not start infinitely soft).
  auto normal_row = [&](int i, const PushContact& c, double overlap, double gap) {
    if (!(overlap > 0)) {
      P.b[std::size_t(i)] += gap / h;
      return;
    }
    const double k_n = std::max(c.hertz_stiffness_N_per_m(overlap), c.hertz_stiffness_N_per_m(c.overlap_m(c.adhesion_N)));
    P.D(i, i) += 1.0 / (k_n * h * h);
    P.b[std::size_t(i)] += -c.hertz_load_N(overlap) / (k_n * h);
  };
  normal_row(0, m.tip, d_tip, g.gap_tip_m);
  normal_row(1, m.substrate, d_sub, g.gap_substrate_m);
  for (int k = 0; k < ncones; ++k) {
    const Cone& c = cones[std::size_t(k)];
    const int slack = c.first + c.generators;
    for (int j = 0; j < c.generators; ++j) {
      P.D(c.first + j, slack) = 1.0;
      P.D(slack, c.first + j) = -1.0;
    }
    P.D(slack, c.normal) = c.mu;
    // The spring in series: the slider sees the relative velocity less the
    // spring's rate, v_s = u + (f' - f) / (k h), with f' = sum beta d / h.
    if (c.stiffness > 0) {
      for (int i = 0; i < c.generators; ++i) {
        double di[2] = {Gn(c.rows[0], c.first + i), c.dims == 2 ? Gn(c.rows[1], c.first + i) : 0.0};
        for (int j = 0; j < c.generators; ++j) {
          const double dij = di[0] * Gn(c.rows[0], c.first + j) + (c.dims == 2 ? di[1] * Gn(c.rows[1], c.first + j) : 0.0);
          P.D(c.first + i, c.first + j) += dij / (c.stiffness * h * h);
        }
        P.b[std::size_t(c.first + i)] -= (di[0] * c.f_prev[0] + di[1] * c.f_prev[1]) / (c.stiffness * h);
      }
    }
    // A contact that opens (p_n = 0) leaves its sliding speed undetermined,
    // a ray of Lemke's method; 1e-10 of the impulse per unit speed fixes it
    // (the friction limit grows by 1e-10 of the attraction at the stage's
    // speed: nothing measurable).
    P.D(slack, slack) = 1e-10 * impulse_unit / velocity_unit;
  }
  if (planar) {
    // The planar problem's bases are few (each contact open or closed, each
    // cone stuck either way, sliding either way or free: 2 x 2 x 5^3): after
    // the previous one and Lemke's, all of them by their distance from the
    // previous one, so that none is missed.
    solve_mlcp(P, s.mlcp, &s.mlcp, MlcpStages::lemke);
    if (s.mlcp.lcp.status != LcpStatus::solved) enumerate_planar_modes(P, cones, ncones, s.mlcp);
  } else {
    const MlcpSolution previous = s.mlcp;
    solve_mlcp(P, s.mlcp, &previous);
    if (s.mlcp.lcp.status != LcpStatus::solved || !s.mlcp.refined) {
      // No verified basis: the regularised LCP, which has a solution for
      // every configuration (physics/numerics/mlcp.hpp; the compliance it
      // adds, at most 1e-7 of each row's unit per impulse unit, is a creep
      // far below kSlipSpeedTolerance).
      const int pivots = s.mlcp.lcp.pivots;
      solve_mlcp_regularised(P, s.mlcp, &previous);
      s.mlcp.lcp.pivots += pivots;
      ++s.regularised_solves;
    }
  }
  s.lcp_pivots += s.mlcp.lcp.pivots;
  if (s.mlcp.lcp.warm) ++s.warm_solves;
  if (!s.mlcp.refined) ++s.unrefined_solves;
  if (s.mlcp.lcp.status != LcpStatus::solved) return;
  // In 3-D a basis that does not verify on the full system keeps the Schur
  // LCP's values, which lose the particle's momentum against the tip's
  // (masses 1e4 apart): not a step to take (the step control shortens it or
  // resolves it as an event).
  if (!planar && !s.mlcp.refined) return;
  out.solved = true;
  using DynVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kLcpMaxSize, 1>;
  DynVec z(nz);
  for (int i = 0; i < nz; ++i) z(i) = s.mlcp.lcp.z[std::size_t(i)];
  Vec9 v_new = Vec9::Zero();
  for (int a = 0; a < nf; ++a) v_new(dof[std::size_t(a)]) = s.mlcp.v[std::size_t(a)];

  // New velocities and positions.
  const Vec9 r = Gn * z;  // local impulses
  Vec9 v_old = Vec9::Zero();
  v_old.segment<3>(0) = s.tip_velocity_m_per_s;
  v_old.segment<3>(3) = s.particle_velocity_m_per_s;
  v_old.segment<3>(6) = ra * s.angular_velocity_rad_per_s;
  const Vec9 v_mid = theta * v_new + (1.0 - theta) * v_old;
  s.tip_m += h * v_mid.segment<3>(0);
  s.particle_m += h * v_mid.segment<3>(3);
  const Vec3 turn = h * v_mid.segment<3>(6) / ra;
  if (turn.norm() > 0) {
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) * s.orientation;
    s.orientation.normalize();
  }
  s.theta_rad -= turn.y();  // about -e_l
  s.tip_velocity_m_per_s = v_new.segment<3>(0);
  s.particle_velocity_m_per_s = v_new.segment<3>(3);
  s.angular_velocity_rad_per_s = v_new.segment<3>(6) / ra;
  s.stage_m += V * h;
  s.time_s += h;

  // The contacts' state at the end of the step: a cone's slack is its
  // sliding speed (0 while it sticks).
  const Vec9 u_end = H * v_new + bias;
  auto slack_of = [&](int k) { return z(cones[std::size_t(k)].first + cones[std::size_t(k)].generators); };
  const double v_tol = kSlipSpeedTolerance * std::max(std::abs(V), 1e-12);
  auto update = [&](FrictionHistory& hist, bool slipping, double speed, bool& slipping_out, double& slip_out) {
    slipping_out = slipping;
    slip_out = slipping ? speed * h : 0.0;
    if (hist.sticking && slipping) ++hist.stick_to_slip;
    hist.total_slip += slip_out;
    hist.slip_since_stick = slipping ? (hist.sticking ? 0.0 : hist.slip_since_stick) + slip_out : 0.0;
    hist.sticking = !slipping;
  };
  // The slider's speed of a cone: the relative velocity less its spring's rate.
  auto slip_speed = [&](int k) {
    const Cone& c = cones[std::size_t(k)];
    double v[2] = {u_end(c.rows[0]), c.dims == 2 ? u_end(c.rows[1]) : 0.0};
    if (c.stiffness > 0) {
      v[0] += (r(c.rows[0]) / h - c.f_prev[0]) / (c.stiffness * h);
      if (c.dims == 2) v[1] += (r(c.rows[1]) / h - c.f_prev[1]) / (c.stiffness * h);
    }
    return std::hypot(v[0], v[1]);
  };
  update(s.tip, slack_of(0) > v_tol, slip_speed(0), out.tip_slipping, out.slip_tip_m);
  update(s.substrate, slack_of(1) > v_tol, slip_speed(1), out.substrate_slipping, out.slip_substrate_m);
  if (rotates) update(s.rolling, slack_of(2) > v_tol, slip_speed(2) / ra, out.rolling_slipping, out.slip_rolling_rad);
  // The springs' forces at the end of the step (the next step's f).
  s.tip.force = (r(kTipT1) * g.t1 + (planar ? 0.0 : r(kTipT2)) * g.t2) / h;
  s.substrate.force = Vec3(r(kSubS), planar ? 0.0 : r(kSubL), 0.0) / h;
  s.rolling.force = rotates ? Vec3(Vec3(planar ? 0.0 : r(kRollS), r(kRollL), planar ? 0.0 : r(kSpin)) * (ra / h)) : Vec3(Vec3::Zero());

  // Forces of the step (the reactions are impulses / h).
  PushForces& f = s.forces;
  const double p_tip = z(0) / h, p_sub = z(1) / h;
  f.tip_load_N = p_tip;
  f.tip_normal_N = p_tip + fn_tip;
  f.tip_friction_N = r(kTipT1) / h;
  f.tip_lateral_friction_N = planar ? 0.0 : r(kTipT2) / h;
  f.substrate_load_N = p_sub;
  f.substrate_normal_N = p_sub + fn_sub;
  f.substrate_friction_N = r(kSubS) / h;
  f.substrate_lateral_friction_N = planar ? 0.0 : r(kSubL) / h;
  f.rolling_moment_N_m = rotates ? -r(kRollL) * ra / h : 0.0;
  f.contact_normal = g.n;
  f.contact_angle_rad = std::atan2(g.n.z(), std::hypot(g.n.x(), g.n.y()));
  f.substrate_contact_radius_m = m.substrate.contact_radius_m(p_sub);
  f.force_on_tip_N = f.tip_normal_N * g.n + f.tip_friction_N * g.t1 + f.tip_lateral_friction_N * g.t2;
  auto utilization = [](double force, double limit, bool slipping) {
    if (slipping) return 1.0;
    return limit > 0 ? std::abs(force) / limit : (force != 0 ? 1.0 : 0.0);
  };
  f.tip_utilization =
      utilization(std::hypot(f.tip_friction_N, f.tip_lateral_friction_N), out.mu_tip * p_tip, out.tip_slipping);
  f.substrate_utilization = utilization(std::hypot(f.substrate_friction_N, f.substrate_lateral_friction_N),
                                        out.mu_substrate * p_sub, out.substrate_slipping);
  f.rolling_utilization =
      rotates ? utilization(std::hypot(r(kRollL), r(kRollS)) / h, out.mu_rolling_m / ra * p_sub, out.rolling_slipping)
              : 0.0;
  out.tip_gap_change_m = geometry(m, s).gap_tip_m - g.gap_tip_m;
}

// ---------------------------------------------------------------------------
// [SECTION] bookkeeping (shear point)

// The shear point (Eq. 7.9): where the utilization of the contact that gave
// way would have crossed 1, extrapolated from its last two sticking steps.
void record_shear(const PushModel& m, const PushState& before, PushState& s) {
  const double ds_prev = before.stage_m - before.previous_stage_m, ds = s.stage_m - before.stage_m;
  const double zeta_before = s.frame.normal_axis.dot(before.tip_m);
  const double zeta_after = s.frame.normal_axis.dot(s.tip_m);
  auto fraction = [&](double u0, double u_prev) {
    const double rate = ds_prev != 0 ? (u0 - u_prev) / ds_prev : 0.0;
    const double frac = (rate > 0 && ds != 0) ? (1.0 - u0) / rate / ds : 1.0;
    return std::clamp(frac, 0.0, 1.0);
  };
  (void)m;
  if (s.shear == ShearKind::none) {
    double frac = -1;
    if (before.substrate.sticking && !s.substrate.sticking) {
      s.shear = ShearKind::substrate;
      frac = fraction(before.forces.substrate_utilization, before.previous_forces.substrate_utilization);
    } else if (before.rolling.sticking && !s.rolling.sticking) {
      s.shear = ShearKind::rolling;
      frac = fraction(before.forces.rolling_utilization, before.previous_forces.rolling_utilization);
    }
    if (frac >= 0) {
      s.shear_stage_m = before.stage_m + frac * ds;
      s.shear_time_s = before.time_s + frac * (s.time_s - before.time_s);
      s.shear_zeta_z_m = zeta_before + frac * (zeta_after - zeta_before);
      s.shear_forces = before.forces;
    }
  }
  if (!s.substrate_sheared && before.substrate.sticking && !s.substrate.sticking) {
    const double frac = fraction(before.forces.substrate_utilization, before.previous_forces.substrate_utilization);
    s.substrate_sheared = true;
    s.substrate_shear_stage_m = before.stage_m + frac * ds;
    s.substrate_shear_zeta_z_m = zeta_before + frac * (zeta_after - zeta_before);
    s.substrate_shear_forces = before.forces;
  }
  s.previous_forces = before.forces;
  s.previous_stage_m = before.stage_m;
}

// ---------------------------------------------------------------------------
// [SECTION] step control

double floor_step_m(const PushModel& m) { return m.length_scale_m / 100.0; }

// Stage increment after an accepted quasi-static step: grow, stay below
// d_c/4 while a contact weakens, and approach a sticking contact's limit in
// halving steps (so onsets are located, not jumped over).
double next_step(const PushModel& m, const PushState& before, const PushState& s, double ds) {
  // A step cut short by the end of a call does not shrink the plan.
  const double next = std::max(std::abs(ds), before.stage_step_m) * 1.5;
  const double d_sub = m.weakening_distance_m(m.substrate, s.forces.substrate_load_N);
  const double d_tip = m.weakening_distance_m(m.tip, s.forces.tip_load_N);
  double cap = std::min(10.0 * m.length_scale_m, 20e-9);
  if (m.out_of_roundness > 0) cap = std::min(cap, std::numbers::pi * m.particle_radius_m / 200.0);
  auto weakening = [](const FrictionHistory& h, double d_c) { return !h.sticking && h.slip_since_stick < d_c; };
  if (weakening(s.substrate, d_sub)) cap = std::min(cap, 0.25 * d_sub);
  if (weakening(s.tip, d_tip)) cap = std::min(cap, 0.25 * d_tip);
  const double floor = floor_step_m(m);
  auto approach = [&](bool sticking, double u_before, double u_now) {
    if (!sticking || std::abs(ds) == 0.0) return;
    const double rate = (u_now - u_before) / std::abs(ds);
    if (rate > 0 && u_now < 1.0) cap = std::min(cap, std::max(0.7 * (1.0 - u_now) / rate, floor));
  };
  approach(s.substrate.sticking, before.forces.substrate_utilization, s.forces.substrate_utilization);
  approach(s.tip.sticking, before.forces.tip_utilization, s.forces.tip_utilization);
  if (!m.options.lock_rotation)
    approach(s.rolling.sticking, before.forces.rolling_utilization, s.forces.rolling_utilization);
  return std::clamp(next, floor / 10.0, std::max(cap, floor / 10.0));
}

// A snap: a contact slipped far more than the stage moved (no nearby
// quasi-static path; the motion is dynamic). A contact that opens or
// closes needs no event: the step's LCP lands it (inelastic impact).
bool snapped(const PushModel& m, const PushState& s, const StepResult& r, double ds) {
  const double snap_s = 5.0 * std::abs(ds) + 0.05 * m.weakening_distance_m(m.substrate, s.forces.substrate_load_N);
  const double snap_t = 5.0 * std::abs(ds) + 0.05 * m.weakening_distance_m(m.tip, s.forces.tip_load_N);
  const bool snap = r.slip_substrate_m > snap_s || r.slip_tip_m > snap_t || r.slip_rolling_rad * m.particle_radius_m > snap_s;
  return snap;
}

// The event's step: 1/kEventStepsPerPeriod of the period of the tip's
// softest mode, the one a slip releases (the stiff mode along the beam, 20x
// faster, is followed by the contact and damped by theta > 1/2).
double event_step_s(const PushState& s) { return s.frame.soft_period_s / kEventStepsPerPeriod; }

std::uint8_t slipping_bits(const PushState& s) {
  return std::uint8_t((s.substrate.sticking ? 0 : 1) | (s.tip.sticking ? 0 : 2) | (s.rolling.sticking ? 0 : 4));
}

// No solution from the LCP solver (not expected: docs/pushing.md Sec. 2):
// hold the configuration, move the stage on and count it.
void hold(PushState& s, double ds, double velocity) {
  ++s.faults;
  s.stage_m += ds;
  s.time_s += std::abs(ds / velocity);
  s.tip_velocity_m_per_s.setZero();
  s.particle_velocity_m_per_s.setZero();
  s.angular_velocity_rad_per_s.setZero();
}

}  // namespace

// ---------------------------------------------------------------------------
// [SECTION] public API

PushState initial_push_state(const PushModel& m) { return initial_push_state(m, m.frame.direction_rad); }

PushState initial_push_state(const PushModel& m, double direction_rad) {
  PushState s;
  s.frame = std::abs(direction_rad - m.frame.direction_rad) < 1e-15 ? m.frame : push_frame(m, direction_rad);
  const double ra = m.particle_radius_m, eps = m.out_of_roundness;
  // At rest the Hertz loads balance the attractions (and the weight).
  const double load_sub = m.substrate.adhesion_N + m.particle_mass_kg * kGravity_m_per_s2;
  s.particle_m = Vec3(0.0, 0.0, ra * (1.0 - eps) + m.substrate.forces.a0_m - m.substrate.overlap_m(load_sub));
  s.particle_start_m = s.particle_m;
  const double b = m.contact_angle_rad;
  const Vec3 n(std::cos(b), 0.0, std::sin(b));
  const double r_t = ra * (1.0 + eps * std::cos(2.0 * b));
  s.tip_rest_m = s.particle_m + (r_t + m.tip_radius_m + m.tip.forces.a0_m - m.tip.overlap_m(m.tip.adhesion_N)) * n;
  s.stage_step_m = m.length_scale_m / 50.0;
  // Without rolling resistance the particle turns freely from the start.
  if (!m.options.lock_rotation && !(m.rolling_fraction > 0)) s.rolling.sticking = false;
  // At rest: the tip's net normal force is zero (P_H = A_ta), the substrate
  // carries the particle's attraction and weight.
  PushForces& f = s.forces;
  f.tip_load_N = m.tip.adhesion_N;
  f.substrate_load_N = load_sub;
  f.substrate_normal_N = m.particle_mass_kg * kGravity_m_per_s2;
  f.contact_normal = n;
  f.contact_angle_rad = b;
  f.substrate_contact_radius_m = m.substrate.contact_radius_m(f.substrate_load_N);
  s.previous_forces = f;
  return s;
}

PushStepReport step_push(const PushModel& m, PushState& s, double dt_s, double velocity) noexcept {
  PushStepReport report;
  if (!(dt_s > 0)) return report;
  if (velocity == 0.0 || !std::isfinite(velocity)) {
    s.time_s += dt_s;
    s.clock_target_s = s.time_s;
    s.tip_velocity_m_per_s.setZero();
    s.particle_velocity_m_per_s.setZero();
    s.angular_velocity_rad_per_s.setZero();
    return report;
  }
  const long faults_before = s.faults;
  // The clock runs to a target kept in the state, so that an event step
  // that ends past one call's end is paid back by the next.
  s.clock_target_s = std::max(s.clock_target_s, s.time_s - dt_s) + dt_s;
  const double floor = floor_step_m(m);
  StepResult r;
  int guard = 0;
  while (s.clock_target_s - s.time_s > 0 && guard < 10000000) {
    ++guard;
    const double remaining = s.clock_target_s - s.time_s;
    if (s.in_event) {
      // A slip event: steps that resolve the tip's period, not cut at the call's end.
      const double h = s.event_step_s;
      PushState next = s;
      moreau_jean_step(m, next, h, kEventTheta, velocity, r);
      if (!r.solved) {
        hold(s, velocity * h, velocity);
        s.in_event = false;
        continue;
      }
      record_shear(m, s, next);
      s = next;
      ++s.event_substeps;
      ++s.event_steps;
      // The event ends when every contact that began to slip in it sticks
      // again (stick-slip), or after kMaxEventSteps (a slip that goes on).
      const std::uint8_t now = slipping_bits(s);
      s.event_new_slip |= std::uint8_t(now & ~s.event_slipping);
      const bool restuck = s.event_new_slip != 0 && (s.event_new_slip & now) == 0;
      const bool nothing = s.event_new_slip == 0 && s.event_steps >= kEventStepsPerPeriod;
      if ((restuck && s.event_steps >= 3) || nothing || s.event_steps >= kMaxEventSteps) {
        // The ringing left (it decays in Q/pi periods) is not resolved: the
        // next quasi-static step takes the state to its equilibrium, and
        // a slip that this takes is the ringing's, not a new event.
        s.settling = true;
        s.in_event = false;
        s.stage_step_m = floor;
      }
      continue;
    }
    // A quasi-static step: implicit Euler over a stage increment.
    const double ds_mag = std::min(s.stage_step_m, std::abs(velocity) * remaining);
    const double ds = std::copysign(ds_mag, velocity);
    const double h = ds_mag / std::abs(velocity);
    PushState next = s;
    moreau_jean_step(m, next, h, 1.0, velocity, r);
    const bool ok = r.solved && (s.settling || !snapped(m, next, r, ds));
    if (!ok) {
      ++s.rejected_steps;
      if (ds_mag > floor) {
        // Shorten to just past the onset predicted from the utilizations.
        double shorter = 0.25;
        auto predict = [&](bool sticking, double u_now, double u_prev) {
          const double ds_prev = s.stage_m - s.previous_stage_m;
          const double rate = ds_prev != 0 ? (u_now - u_prev) / std::abs(ds_prev) : 0.0;
          if (sticking && rate > 0 && u_now < 1.0) shorter = std::min(shorter, 1.001 * (1.0 - u_now) / rate / ds_mag);
        };
        predict(s.substrate.sticking, s.forces.substrate_utilization, s.previous_forces.substrate_utilization);
        predict(s.tip.sticking, s.forces.tip_utilization, s.previous_forces.tip_utilization);
        predict(s.rolling.sticking, s.forces.rolling_utilization, s.previous_forces.rolling_utilization);
        s.stage_step_m = std::max(floor, ds_mag * std::clamp(shorter, 0.01, 0.25));
        continue;
      }
      if (!r.solved) {
        hold(s, ds, velocity);
        continue;
      }
      // Already short: resolve the slip dynamically from here.
      s.in_event = true;
      s.event_steps = 0;
      s.event_slipping = slipping_bits(s);
      s.event_new_slip = 0;
      s.event_step_s = event_step_s(s);
      ++s.events;
      ++report.events;
      continue;
    }
    record_shear(m, s, next);
    next.stage_step_m = next_step(m, s, next, ds);
    next.settling = false;
    s = next;
    ++s.quasi_static_steps;
    ++report.quasi_static_steps;
  }
  report.fault = s.faults > faults_before;
  return report;
}

PushSample observe(const PushModel& m, const PushState& s) noexcept {
  (void)m;
  PushSample o;
  o.time_s = s.time_s;
  o.stage_m = s.stage_m;
  const Deflections d = deflections_of_displacement(s.frame, s.tip_m);
  o.zeta_y_m = d.zeta_y_m;
  o.zeta_z_m = d.zeta_z_m;
  o.zeta_lateral_m = d.zeta_lateral_m;
  const Vec3 moved = s.particle_m - s.particle_start_m;
  o.particle_y_m = moved.x();
  o.particle_lateral_m = moved.y();
  o.particle_z_m = moved.z();
  o.theta_rad = s.theta_rad;
  o.beta_tilde_rad = s.forces.contact_angle_rad;
  o.pushed_m = s.stage_m - o.particle_y_m;
  o.forces = s.forces;
  o.substrate_slipping = s.substrate.sticking ? 0 : 1;
  o.tip_slipping = s.tip.sticking ? 0 : 1;
  o.rolling_slipping = s.rolling.sticking ? 0 : 1;
  return o;
}

}  // namespace telenano::physics
