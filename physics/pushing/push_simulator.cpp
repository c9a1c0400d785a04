// The pushing simulator: quasi-static equilibrium steps with the friction
// return mapping, and explicit tip dynamics for slip events
// (physics/pushing/push_simulator.hpp; derivations in docs/pushing.md).
#include "physics/pushing/push_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace telenano::physics {

namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mask = std::array<bool, 5>;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int kMaxNewton = 40;
constexpr double kResidualTolerance = 1e-6;  // of the force scale A_as + A_ta (~1e-12 N, i.e. ~1e-14 m at 100 N/m)
constexpr double kStallTolerance = 1e-5;     // ~1e-11 N: where a Newton stall at a kink is accepted
constexpr int kEventSubstepsPerPeriod = 24;
constexpr double kEventParticleMassFraction = 0.1;  // m_p / m_c* in slip events
constexpr int kMaxEventSubsteps = 4 * kEventSubstepsPerPeriod;

// ----------------------------------------------------------- friction law
// One contact's return mapping (Coulomb with linear slip weakening): the
// trial force opposes the relative displacement dw; when it exceeds the
// limit mu(s) P the contact slips by the amount that brings it back to the
// (weakened) limit. A sticking contact is healed (s = 0, mu = mu_s).
//
// The law has three smooth branches: stick, slip while weakening, slip at
// mu_k. The Newton iteration fixes each contact's branch (so it solves a
// smooth system and converges quadratically) and then checks it against
// the branch the law itself picks at the solution (an active-set method);
// `natural` is that branch.
enum class Branch : std::uint8_t { automatic, stick, weakening, kinetic, free };

struct MapResult {
  double force = 0;
  double slip_since = 0;
  double slip = 0;  // slip in this increment
  bool stick = true;
  double utilization = 0;  // |trial| / limit
  Branch branch = Branch::stick, natural = Branch::stick;
};

double weakened_mu(double mu_s, double mu_k, double d_c, double s) {
  if (s >= d_c) return mu_k;
  return mu_k + (mu_s - mu_k) * (1.0 - s / d_c);
}

MapResult return_map(const FrictionHistory& h, double k, double dw, double load, double mu_s, double mu_k,
                     double d_c, Branch forced) {
  MapResult r;
  const double s0 = h.sticking ? 0.0 : h.slip_since_stick;
  if (!(load > 0) || !(k > 0)) {  // out of contact: no tangential force
    r.stick = false;
    r.slip = std::abs(dw);
    r.slip_since = s0 + r.slip;
    r.utilization = 1.0;
    r.branch = r.natural = Branch::free;
    return r;
  }
  const double trial = h.force - k * dw;
  const double mag = std::abs(trial);
  const double limit = load * weakened_mu(mu_s, mu_k, d_c, s0);
  r.utilization = limit > 0 ? mag / limit : (mag > 0 ? inf : 0.0);
  const double weakening_rate = load * (mu_s - mu_k) / d_c;
  const bool can_weaken = s0 < d_c && mu_s > mu_k && k - weakening_rate > 0.05 * k;
  // mag - k slip = load mu(s0) - weakening_rate slip (weakening), or = load mu_k.
  const double slip_weakening = can_weaken ? (mag - limit) / (k - weakening_rate) : 0.0;
  const double slip_kinetic = (mag - load * mu_k) / k;
  // A slipping contact sticks again only when its trial force falls clearly
  // below the limit (a tie at round-off is not a stop of the slip).
  if (mag <= (h.sticking ? limit : limit * (1.0 - 1e-6)))
    r.natural = Branch::stick;
  else if (can_weaken && s0 + slip_weakening <= d_c)
    r.natural = Branch::weakening;
  else
    r.natural = Branch::kinetic;
  Branch b = forced == Branch::automatic || forced == Branch::free ? r.natural : forced;
  if (b == Branch::weakening && !can_weaken) b = Branch::kinetic;
  r.branch = b;
  if (b == Branch::stick) {
    r.force = trial;
    return r;
  }
  const double slip = b == Branch::weakening ? slip_weakening : slip_kinetic;
  r.force = std::copysign(mag - k * slip, trial);
  r.slip = std::max(slip, 0.0);
  r.slip_since = s0 + r.slip;
  r.stick = false;
  r.utilization = std::max(r.utilization, 1.0);
  return r;
}

struct Branches {
  Branch substrate = Branch::automatic, tip = Branch::automatic, rolling = Branch::automatic;
  bool operator==(const Branches&) const = default;
};

void apply(FrictionHistory& h, const MapResult& r) {
  if (h.sticking && !r.stick) ++h.stick_to_slip;
  h.force = r.force;
  h.slip_since_stick = r.stick ? 0.0 : r.slip_since;
  h.total_slip += r.slip;
  h.sticking = r.stick;
}

// ------------------------------------------------------------- residual
// Inertia in a slip event: BDF2 (BDF1 on the first substep) for x' = v,
// v' = a on all five coordinates, so each balance reads
// F_i - c_i v_i(x) - m_i a_i(x) = 0. The tip carries m_c* and the cantilever
// damping; the particle carries a scaled mass m_p (docs/pushing.md, "Slip
// events": its real mass would need ns steps; a tenth of m_c* keeps it from
// jumping while changing the slip by little). BDF2 keeps the slip
// oscillation (its damping is O((w dt)^3) per step) and damps the stiff
// modes the step does not resolve.
struct EventDynamics {
  double dt = 0;
  int order = 1;
  Vec5 mass = Vec5::Zero(), damping = Vec5::Zero();
  Vec5 x_n = Vec5::Zero(), v_n = Vec5::Zero(), x_nm1 = Vec5::Zero(), v_nm1 = Vec5::Zero();
  Vec5 velocity(const Vec5& x) const {
    if (order == 1) return (x - x_n) / dt;
    return (3.0 * x - 4.0 * x_n + x_nm1) / (2.0 * dt);
  }
  Vec5 acceleration(const Vec5& x) const {
    const Vec5 v = velocity(x);
    if (order == 1) return (v - v_n) / dt;
    return (3.0 * v - 4.0 * v_n + v_nm1) / (2.0 * dt);
  }
  // d(c v + m a)/dx on the diagonal.
  Vec5 diagonal() const {
    const double dv = (order == 1 ? 1.0 : 1.5) / dt;
    return damping * dv + mass * (dv * dv);
  }
};

struct Eval {
  Vec5 residual = Vec5::Zero();  // tip force balance (2), particle force (2), moment / R_a; / force scale
  MapResult substrate, tip, rolling;
  PushForces forces;
};

Vec5 pack(const PushState& s, double radius) {
  Vec5 x;
  x << s.tip_m.x(), s.tip_m.y(), s.particle_m.x(), s.particle_m.y(), radius * s.theta_rad;
  return x;
}

double force_scale(const PushModel& m) { return m.substrate.adhesion_N + m.tip.adhesion_N; }

// Forces and balances of configuration x (tip u, particle P, R_a theta) at
// stage position `stage`, with the friction histories of s0 (the step start).
void evaluate(const PushModel& m, const PushState& s0, const Vec5& x, double stage, const EventDynamics* dyn,
              const Branches& branches, Eval& e) {
  const double ra = m.particle_radius_m, eps = m.out_of_roundness;
  const Vec2 u(x(0), x(1)), p(x(2), x(3));
  const double theta = x(4) / ra, dtheta = theta - s0.theta_rad;

  // Particle-substrate contact at the bottom (Eq. 7.4); body-frame radius
  // R_a (1 + eps cos 2 phi) at phi = -pi/2 - theta.
  const double r_b = eps > 0 ? ra * (1.0 - eps * std::cos(2.0 * theta)) : ra;
  const double h_s = p.y() - r_b;
  const double n_up = m.substrate.normal_force_N(h_s);
  const double load_s = m.substrate.hertz_load_N(h_s);
  const double k_s = m.substrate.tangential_stiffness_N_per_m(h_s);
  const double dw_s = (p.x() - s0.particle_m.x()) + r_b * dtheta - (stage - s0.stage_m);
  const double a_s = m.substrate.contact_radius_at_gap_m(h_s);
  const double dc_s = m.slip_weakening_m > 0 ? m.slip_weakening_m : std::max(a_s, 1e-12);
  e.substrate = return_map(s0.substrate, k_s, dw_s, load_s, m.substrate.mu_static, m.substrate.mu_kinetic, dc_s,
                           branches.substrate);
  const double f_s = e.substrate.force;

  // Rolling resistance: M_r = lambda_r a P_H over a tilting spring (4/3) E* a^3.
  double moment = 0;
  if (!m.options.lock_rotation) {
    const double m_r = m.rolling_fraction * a_s * load_s;
    const double k_r = m.substrate.stiffness_scale * 4.0 / 3.0 * m.substrate.reduced_modulus_Pa * a_s * a_s * a_s;
    e.rolling = return_map(s0.rolling, k_r, dtheta, m_r, 1.0, 1.0, 1.0, branches.rolling);
    moment = e.rolling.force;
  }

  // Tip-particle contact on the line of centres (Eq. 7.5, Derjaguin R~).
  const Vec2 d = s0.tip_rest_m + u - p;
  const double dist = d.norm();
  const Vec2 n = d / dist, t(-n.y(), n.x());
  const double r_t = eps > 0 ? ra * (1.0 + eps * std::cos(2.0 * (std::atan2(n.y(), n.x()) - theta))) : ra;
  const double h_t = dist - r_t - m.tip_radius_m;
  const double n_t = m.tip.normal_force_N(h_t);
  const double load_t = m.tip.hertz_load_N(h_t);
  const double k_t = m.tip.tangential_stiffness_N_per_m(h_t);
  const double dw_t = ((u - s0.tip_m) - (p - s0.particle_m)).dot(t) - r_t * dtheta;
  const double dc_t = m.slip_weakening_m > 0 ? m.slip_weakening_m : std::max(m.tip.contact_radius_at_gap_m(h_t), 1e-12);
  e.tip = return_map(s0.tip, k_t, dw_t, load_t, m.tip.mu_static, m.tip.mu_kinetic, dc_t, branches.tip);
  const double f_t = e.tip.force;  // on the tip along +t

  // Balances: the tip (quasi-static) and the massless particle.
  const Vec2 on_tip = n_t * n + f_t * t;
  Vec2 tip_balance = on_tip - m.stiffness_N_per_m * u;
  Vec2 particle_balance = -on_tip + Vec2(f_s, n_up);
  double moment_balance = -r_t * f_t + r_b * f_s + moment;
  if (dyn) {
    const Vec5 inertial = dyn->damping.cwiseProduct(dyn->velocity(x)) + dyn->mass.cwiseProduct(dyn->acceleration(x));
    tip_balance -= Vec2(inertial(0), inertial(1));
    particle_balance -= Vec2(inertial(2), inertial(3));
    moment_balance -= inertial(4) * ra;  // the Theta row is a moment / R_a
  }
  const double scale = 1.0 / force_scale(m);
  e.residual << tip_balance.x() * scale, tip_balance.y() * scale, particle_balance.x() * scale,
      particle_balance.y() * scale, moment_balance / ra * scale;

  PushForces& f = e.forces;
  f.tip_normal_N = n_t;
  f.tip_friction_N = f_t;
  f.substrate_load_N = load_s;
  f.substrate_normal_N = n_up;
  f.substrate_friction_N = f_s;
  f.rolling_moment_N_m = moment;
  f.tip_load_N = load_t;
  f.contact_normal = n;
  f.substrate_contact_radius_m = a_s;
  f.substrate_utilization = e.substrate.utilization;
  f.rolling_utilization = e.rolling.utilization;
  f.tip_utilization = e.tip.utilization;
  f.force_on_tip_N = on_tip;
}

// Solve J dx = -r by Gaussian elimination with partial pivoting (5 x 5;
// faster than the general LU). False when J is singular.
bool solve_linear(Mat5 a, Vec5 b, Vec5& x) {
  for (int c = 0; c < 5; ++c) {
    int piv = c;
    for (int r = c + 1; r < 5; ++r)
      if (std::abs(a(r, c)) > std::abs(a(piv, c))) piv = r;
    if (!(std::abs(a(piv, c)) > 0)) return false;
    if (piv != c) {
      a.row(piv).swap(a.row(c));
      std::swap(b(piv), b(c));
    }
    const double inv = 1.0 / a(c, c);
    for (int r = c + 1; r < 5; ++r) {
      const double f = a(r, c) * inv;
      if (f == 0.0) continue;
      for (int k = c + 1; k < 5; ++k) a(r, k) -= f * a(c, k);
      b(r) -= f * b(c);
    }
  }
  for (int r = 4; r >= 0; --r) {
    double v = b(r);
    for (int k = r + 1; k < 5; ++k) v -= a(r, k) * x(k);
    x(r) = v / a(r, r);
  }
  return x.allFinite();
}

// ----------------------------------------------------------------- Newton
// Damped Newton on the active coordinates. The Jacobian of the quasi-static
// balances is taken by finite differences and kept (in the state's cache)
// while it still converges fast: in a steady phase consecutive steps share
// it, and a change of a contact's state or a slow iteration refreshes it.
// The inertia of a slip event adds (b dv/du + m da/du) to the tip rows.
// Returns false when no equilibrium was found.
// `e` may come in already evaluated at x on these branches (have_eval).
bool newton(const PushModel& m, PushState& s, Vec5& x, double stage, const Mask& active, const EventDynamics* dyn,
            const Branches& branches, Eval& e, bool have_eval = false) {
  PushJacobianCache& cache = s.jacobian;
  const std::uint8_t codes[3] = {std::uint8_t(branches.substrate), std::uint8_t(branches.tip),
                                 std::uint8_t(branches.rolling)};
  if (cache.branches[0] != codes[0] || cache.branches[1] != codes[1] || cache.branches[2] != codes[2])
    cache.valid = false;
  Eval trial;
  if (!have_eval) evaluate(m, s, x, stage, dyn, branches, e);
  auto masked_norm = [&](const Eval& ev) {
    double r = 0;
    for (int i = 0; i < 5; ++i)
      if (active[i]) r = std::max(r, std::abs(ev.residual(i)));
    return r;
  };
  double norm = masked_norm(e);
  constexpr double h = 2e-15;  // m: far below every contact length, far above round-off of ~1e-6 m positions
  const double scale = 1.0 / force_scale(m);
  const Vec5 inertia = dyn ? Vec5(dyn->diagonal() * scale) : Vec5(Vec5::Zero());
  bool fresh = false;
  for (int it = 0; it < kMaxNewton; ++it) {
    if (!(norm == norm)) return false;
    if (norm < kResidualTolerance) return true;
    ++s.newton_iterations;
    if (!cache.valid) {
      // Finite differences of the quasi-static balances (dyn = nullptr).
      Eval base;
      evaluate(m, s, x, stage, nullptr, branches, base);
      for (int j = 0; j < 5; ++j) {
        Vec5 xp = x;
        xp(j) += h;
        evaluate(m, s, xp, stage, nullptr, branches, trial);
        cache.jacobian.col(j) = (trial.residual - base.residual) / h;
      }
      cache.valid = true;
      for (int i = 0; i < 3; ++i) cache.branches[i] = codes[i];
      fresh = true;
      ++s.jacobians;
    }
    Mat5 jac = cache.jacobian;
    for (int i = 0; i < 5; ++i) jac(i, i) -= inertia(i);
    Vec5 r = e.residual;
    for (int i = 0; i < 5; ++i)
      if (!active[i]) {
        r(i) = 0;
        jac.row(i).setZero();
        jac.col(i).setZero();
        jac(i, i) = 1.0;
      }
    Vec5 dx;
    if (!solve_linear(jac, -r, dx)) {
      if (fresh) return false;
      cache.valid = false;
      continue;
    }
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < (fresh ? 12 : 1); ++ls) {
      const Vec5 xt = x + lambda * dx;
      evaluate(m, s, xt, stage, dyn, branches, trial);
      const double nt = masked_norm(trial);
      if (nt < (fresh ? (1.0 - 1e-4 * lambda) : 0.1) * norm) {
        x = xt;
        e = trial;
        norm = nt;
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) {
      if (!fresh) {  // the kept Jacobian no longer serves: refresh it
        cache.valid = false;
        continue;
      }
      return norm < kStallTolerance;  // round-off or a kink left in the law
    }
  }
  return norm < kStallTolerance;
}

// Active set: fix the friction branches the laws pick at the start, solve
// the smooth system, and repeat with the branches the laws pick at the
// solution until they agree.
bool solve(const PushModel& m, PushState& s, Vec5& x, double stage, const Mask& active, const EventDynamics* dyn,
           Eval& e) {
  // Start from the branches of the step start (a contact keeps sticking or
  // slipping unless the solution says otherwise): the path-following choice
  // among the several equilibria frictional contacts can have.
  Eval start;
  evaluate(m, s, x, stage, dyn, Branches{}, start);
  auto initial = [](const FrictionHistory& h, const MapResult& r) {
    if (h.sticking) return Branch::stick;
    return r.natural == Branch::stick ? Branch::weakening : r.natural;
  };
  Branches branches{initial(s.substrate, start.substrate), initial(s.tip, start.tip),
                    initial(s.rolling, start.rolling)};
  if (start.substrate.natural == Branch::free) branches.substrate = Branch::free;
  if (start.tip.natural == Branch::free) branches.tip = Branch::free;
  const Vec5 x0 = x;
  Branches previous = branches;
  // The start evaluation already is the one on its own natural branches.
  const bool start_serves = branches == Branches{start.substrate.natural, start.tip.natural, start.rolling.natural};
  if (start_serves) e = start;
  for (int pass = 0; pass < 8; ++pass) {
    const bool ok = newton(m, s, x, stage, active, dyn, branches, e, pass == 0 && start_serves);
    Branches natural{e.substrate.natural, e.tip.natural, e.rolling.natural};
    if (m.options.lock_rotation) natural.rolling = branches.rolling;
    if (ok && natural == branches) return true;
    if (pass > 0 && natural == previous) {
      // Stick and weakening each say "the other": the contact is past the
      // point where it can weaken in equilibrium and snaps to mu_k.
      auto snap = [](Branch& next, Branch now) {
        if ((next == Branch::stick && now == Branch::weakening) || (next == Branch::weakening && now == Branch::stick))
          next = Branch::kinetic;
      };
      snap(natural.substrate, branches.substrate);
      snap(natural.tip, branches.tip);
    }
    previous = branches;
    if (!ok) {
      x = x0;
      if (natural == branches) {
        // A contact that weakens faster than the massless particle's
        // support stiffens has no equilibrium on its weakening branch: the
        // particle snaps to the weakened (kinetic) side.
        bool changed = false;
        for (Branch* b : {&natural.substrate, &natural.tip})
          if (*b == Branch::weakening) *b = Branch::kinetic, changed = true;
        if (!changed) break;
      }
    }
    branches = natural;
  }
  // The active set cycled or failed (e.g. the tip left the particle, whose
  // substrate contact must then stop): try sticking contacts, then let the
  // laws choose their branch at every iterate.
  auto keep_free = [](Branch b, Branch natural) { return natural == Branch::free ? Branch::free : b; };
  const Branches tries[3] = {
      {keep_free(Branch::stick, start.substrate.natural), Branch::automatic, Branch::automatic},
      {Branch::automatic, keep_free(Branch::stick, start.tip.natural), Branch::automatic},
      {keep_free(Branch::stick, start.substrate.natural), keep_free(Branch::stick, start.tip.natural), Branch::stick}};
  for (const Branches& b : tries) {
    x = x0;
    Branches fixed = b;
    if (fixed.substrate == Branch::automatic) fixed.substrate = start.substrate.natural;
    if (fixed.tip == Branch::automatic) fixed.tip = start.tip.natural;
    if (fixed.rolling == Branch::automatic) fixed.rolling = start.rolling.natural;
    if (newton(m, s, x, stage, active, dyn, fixed, e)) {
      Branches natural{e.substrate.natural, e.tip.natural, e.rolling.natural};
      if (m.options.lock_rotation) natural.rolling = fixed.rolling;
      if (natural == fixed) return true;
    }
  }
  x = x0;
  return newton(m, s, x, stage, active, dyn, Branches{}, e);
}

// ------------------------------------------------------------- commit
void commit(const PushModel& m, PushState& s, const Vec5& x, double stage, double dt, const Eval& e) {
  const PushForces before = s.forces;
  const bool substrate_stuck = s.substrate.sticking, rolling_stuck = s.rolling.sticking;
  const double zeta_before = m.normal_axis.dot(s.tip_m);
  const double stage_before = s.stage_m, time_before = s.time_s;

  s.tip_m = Vec2(x(0), x(1));
  s.particle_m = Vec2(x(2), x(3));
  s.theta_rad = x(4) / m.particle_radius_m;
  s.stage_m = stage;
  s.time_s += dt;
  apply(s.substrate, e.substrate);
  apply(s.tip, e.tip);
  if (!m.options.lock_rotation) apply(s.rolling, e.rolling);
  s.forces = e.forces;
  s.forces.contact_angle_rad = std::atan2(e.forces.contact_normal.y(), e.forces.contact_normal.x());

  // The shear point (Eq. 7.9): interpolated where the utilization of the
  // contact that gave way crossed 1.
  if (s.shear == ShearKind::none) {
    double u0 = 0, u_prev = 0;
    if (substrate_stuck && !s.substrate.sticking) {
      s.shear = ShearKind::substrate;
      u0 = before.substrate_utilization, u_prev = s.previous_forces.substrate_utilization;
    } else if (rolling_stuck && !s.rolling.sticking) {
      s.shear = ShearKind::rolling;
      u0 = before.rolling_utilization, u_prev = s.previous_forces.rolling_utilization;
    }
    if (s.shear != ShearKind::none) {
      // Extrapolate the sticking contact's utilization from its last two
      // steps to 1 (the trial utilization after a slip says nothing).
      const double ds_prev = stage_before - s.previous_stage_m, ds = stage - stage_before;
      const double rate = ds_prev != 0 ? (u0 - u_prev) / ds_prev : 0.0;
      double frac = (rate > 0 && ds != 0) ? (1.0 - u0) / rate / ds : 1.0;
      frac = std::clamp(frac, 0.0, 1.0);
      s.shear_stage_m = stage_before + frac * (stage - stage_before);
      s.shear_time_s = time_before + frac * dt;
      s.shear_zeta_z_m = zeta_before + frac * (m.normal_axis.dot(s.tip_m) - zeta_before);
      s.shear_forces = before;
    }
  }
  if (!s.substrate_sheared && substrate_stuck && !s.substrate.sticking) {
    const double ds_prev = stage_before - s.previous_stage_m, ds = stage - stage_before;
    const double rate = ds_prev != 0 ? (before.substrate_utilization - s.previous_forces.substrate_utilization) / ds_prev : 0.0;
    const double frac = std::clamp((rate > 0 && ds != 0) ? (1.0 - before.substrate_utilization) / rate / ds : 1.0, 0.0, 1.0);
    s.substrate_sheared = true;
    s.substrate_shear_stage_m = stage_before + frac * ds;
    s.substrate_shear_zeta_z_m = zeta_before + frac * (m.normal_axis.dot(s.tip_m) - zeta_before);
    s.substrate_shear_forces = before;
  }
  s.previous_forces = before;
  s.previous_stage_m = stage_before;
}

// ------------------------------------------------------ quasi-static step
enum class StepResult { ok, failed };

StepResult quasi_static_step(const PushModel& m, PushState& s, double ds, double dt, double& crossing) {
  const Vec5 x0 = pack(s, m.particle_radius_m);
  Vec5 x = x0 + s.slope * ds;
  if (m.options.lock_rotation) x(4) = x0(4);
  const Mask active = {true, true, true, true, !m.options.lock_rotation};
  Eval e;
  crossing = 1.0;
  const bool ok = solve(m, s, x, s.stage_m + ds, active, nullptr, e);
  // Where a sticking contact's utilization crossed 1 within this step.
  auto cross = [&](bool sticking, double u_before, double u_after) {
    if (sticking && u_after > 1.0 && u_after > u_before && std::isfinite(u_after))
      crossing = std::min(crossing, (1.0 - u_before) / (u_after - u_before));
  };
  cross(s.substrate.sticking, s.forces.substrate_utilization, e.substrate.utilization);
  cross(s.tip.sticking, s.forces.tip_utilization, e.tip.utilization);
  if (!m.options.lock_rotation) cross(s.rolling.sticking, s.forces.rolling_utilization, e.rolling.utilization);
  if (!ok) return StepResult::failed;
  // A snap: a contact slipped far more than the stage moved (no nearby
  // quasi-static equilibrium; the slip is dynamic).
  const double snap_s = 5.0 * std::abs(ds) + 0.05 * m.weakening_distance_m(m.substrate, e.forces.substrate_load_N);
  const double snap_t = 5.0 * std::abs(ds) + 0.05 * m.weakening_distance_m(m.tip, e.forces.tip_load_N);
  if (e.substrate.slip > snap_s || e.tip.slip > snap_t ||
      (!m.options.lock_rotation && e.rolling.slip * m.particle_radius_m > snap_s))
    return StepResult::failed;
  if (ds != 0.0) s.slope = (x - x0) / ds;
  commit(m, s, x, s.stage_m + ds, dt, e);
  ++s.quasi_static_steps;
  return StepResult::ok;
}

// Step size after an accepted step: grow while Newton is easy, stay below
// d_c/4 while a contact weakens, and approach a sticking contact's limit in
// halving steps (so onsets are located, not jumped over).
double next_step(const PushModel& m, const PushState& s, double ds, const PushForces& before, int iterations) {
  const double grow = iterations <= 6 ? 1.5 : (iterations > 14 ? 0.5 : 1.0);
  const double next = std::abs(ds) * grow;
  const double d_sub = m.weakening_distance_m(m.substrate, s.forces.substrate_load_N);
  const double d_tip = m.weakening_distance_m(m.tip, s.forces.tip_load_N);
  double cap = std::min(10.0 * m.length_scale_m, 20e-9);
  if (m.out_of_roundness > 0) cap = std::min(cap, 3.14159265358979 * m.particle_radius_m / 200.0);
  auto weakening = [](const FrictionHistory& h, double d_c) { return !h.sticking && h.slip_since_stick < d_c; };
  if (weakening(s.substrate, d_sub)) cap = std::min(cap, 0.25 * d_sub);
  if (weakening(s.tip, d_tip)) cap = std::min(cap, 0.25 * d_tip);
  const double floor = m.length_scale_m / 100.0;
  auto approach = [&](bool sticking, double u_before, double u_now) {
    if (!sticking || std::abs(ds) == 0.0) return;
    const double rate = (u_now - u_before) / std::abs(ds);
    if (rate > 0 && u_now < 1.0) cap = std::min(cap, std::max(0.7 * (1.0 - u_now) / rate, floor));
  };
  approach(s.substrate.sticking, before.substrate_utilization, s.forces.substrate_utilization);
  approach(s.tip.sticking, before.tip_utilization, s.forces.tip_utilization);
  if (!m.options.lock_rotation)
    approach(s.rolling.sticking, before.rolling_utilization, s.forces.rolling_utilization);
  return std::clamp(next, floor / 10.0, std::max(cap, floor / 10.0));
}

// ---------------------------------------------------------- slip event
// The tip's inertia integrated (BDF2, 1/40 of the period of the tip in the
// direction it was moving) with the massless particle in equilibrium at
// every substep, from the stage position where the quasi-static equilibrium
// was lost, until a contact that slipped sticks again (stick-slip) or for
// 4 periods.
void slip_event(const PushModel& m, PushState& s, double jump_m, double velocity) {
  ++s.events;
  const Vec2 rate(s.slope(0), s.slope(1));
  double k_dir = 0;
  if (rate.norm() > 0) {
    const Vec2 dir = rate.normalized();
    k_dir = dir.dot(m.stiffness_N_per_m * dir);
  }
  const double two_pi = 6.283185307179586;
  double period = k_dir > 0 ? two_pi * std::sqrt(m.mass_kg / k_dir) : m.soft_period_s;
  period = std::clamp(period, m.stiff_period_s, m.soft_period_s);
  EventDynamics dyn;
  dyn.dt = period / kEventSubstepsPerPeriod;
  const double m_p = kEventParticleMassFraction * m.mass_kg;
  dyn.mass << m.mass_kg, m.mass_kg, m_p, m_p, 0.4 * m_p;  // I0 = 2 m R^2/5 on R theta
  dyn.damping << m.damping_N_s_per_m, m.damping_N_s_per_m, 0, 0, 0;
  dyn.order = 1;
  dyn.x_n = pack(s, m.particle_radius_m);
  dyn.v_n = s.slope * velocity;
  const Mask active = {true, true, true, true, !m.options.lock_rotation};
  Eval e;
  double extra_stage = jump_m;
  for (int k = 0; k < kMaxEventSubsteps; ++k) {
    const double ds = extra_stage + velocity * dyn.dt;
    const double dtime = dyn.dt + (velocity != 0 ? std::abs(extra_stage / velocity) : 0.0);
    extra_stage = 0;
    Vec5 x = pack(s, m.particle_radius_m) + dyn.v_n * dyn.dt;
    if (m.options.lock_rotation) x(4) = dyn.x_n(4);
    if (!solve(m, s, x, s.stage_m + ds, active, &dyn, e)) {
      // No equilibrium even with inertia: count a fault and move the stage
      // on, so that time always advances.
      ++s.faults;
      s.stage_m += ds;
      s.time_s += dtime;
      break;
    }
    const bool sub0 = s.substrate.sticking, tip0 = s.tip.sticking, roll0 = s.rolling.sticking;
    commit(m, s, x, s.stage_m + ds, dtime, e);
    ++s.event_substeps;
    const Vec5 v = dyn.velocity(x);
    dyn.x_nm1 = dyn.x_n;
    dyn.v_nm1 = dyn.v_n;
    dyn.x_n = x;
    dyn.v_n = v;
    dyn.order = 2;
    const bool restuck = (!sub0 && s.substrate.sticking) || (!tip0 && s.tip.sticking) ||
                         (!m.options.lock_rotation && !roll0 && s.rolling.sticking);
    if (restuck && k >= 2) break;
  }
  s.tip_velocity_m_per_s = Vec2::Zero();
  s.slope.setZero();
}

}  // namespace

PushState initial_push_state(const PushModel& m) {
  PushState s;
  const double ra = m.particle_radius_m, eps = m.out_of_roundness;
  s.particle_m = Vec2(0.0, ra * (1.0 - eps) + m.substrate_gap0_m);
  s.particle_start_m = s.particle_m;
  const double r_t = ra * (1.0 + eps * std::cos(2.0 * m.contact_angle_rad));
  s.tip_rest_m = s.particle_m + (r_t + m.tip_radius_m + m.tip_gap0_m) * m.contact_normal;
  s.stage_step_m = m.length_scale_m / 50.0;
  // Without rolling resistance the particle turns freely from the start.
  if (!m.options.lock_rotation && !(m.rolling_fraction > 0)) s.rolling.sticking = false;
  Eval e;
  evaluate(m, s, pack(s, ra), 0.0, nullptr, Branches{}, e);
  s.forces = e.forces;
  s.forces.contact_angle_rad = m.contact_angle_rad;
  return s;
}

PushStepReport step_push(const PushModel& m, PushState& s, double dt_s, double velocity) noexcept {
  PushStepReport report;
  if (!(dt_s > 0)) return report;
  if (velocity == 0.0 || !std::isfinite(velocity)) {
    s.time_s += dt_s;
    s.clock_target_s = s.time_s;
    s.tip_velocity_m_per_s = Vec2::Zero();
    return report;
  }
  const long faults_before = s.faults;
  // The clock runs to a target kept in the state, so that a slip event that
  // ends past one call's end is paid back by the next (the stage follows
  // the requested time to within one event, and exactly on the sum).
  s.clock_target_s = std::max(s.clock_target_s, s.time_s - dt_s) + dt_s;
  double remaining = s.clock_target_s - s.time_s;
  int guard = 0;
  while (remaining > 0 && guard < 10000000) {
    ++guard;
    const double ds_mag = std::min(s.stage_step_m, std::abs(velocity) * remaining);
    const double ds = std::copysign(ds_mag, velocity);
    const double dt = ds_mag / std::abs(velocity);
    const PushForces before = s.forces;
    const long iters_before = s.newton_iterations;
    double crossing = 1.0;
    if (quasi_static_step(m, s, ds, dt, crossing) == StepResult::ok) {
      remaining -= dt;
      ++report.quasi_static_steps;
      s.tip_velocity_m_per_s = Vec2(s.slope(0), s.slope(1)) * velocity;
      s.stage_step_m = next_step(m, s, ds, before, int(s.newton_iterations - iters_before));
      continue;
    }
    // No equilibrium at this step: shorten it to just past the onset, and
    // when it is already short, resolve the slip dynamically.
    const double floor = m.length_scale_m / 100.0;
    if (ds_mag > floor) {
      const double shorter = crossing < 0.9 ? crossing * 1.001 : 0.25;
      s.stage_step_m = std::max(floor, ds_mag * std::min(shorter, 0.25));
      continue;
    }
    const double time_before = s.time_s;
    const long faults_in = s.faults;
    slip_event(m, s, ds, velocity);
    ++report.events;
    remaining -= s.time_s - time_before;
    s.stage_step_m = floor;
    if (s.faults > faults_in) {
      // No equilibrium here even dynamically (a frictional inconsistency of
      // the massless particle): hold the configuration and move the stage on
      // by doubling lengths until a step solves again (counted in faults).
      s.skip_m = s.skip_m > 0 ? std::min(2.0 * s.skip_m, 100.0 * floor) : floor;
      const double skip = std::min(s.skip_m, std::abs(velocity) * std::max(remaining, 0.0));
      s.stage_m += std::copysign(skip, velocity);
      s.time_s += skip / std::abs(velocity);
      remaining -= skip / std::abs(velocity);
    } else {
      s.skip_m = 0;
    }
  }
  report.fault = s.faults > faults_before;
  return report;
}

PushSample observe(const PushModel& m, const PushState& s) noexcept {
  PushSample o;
  o.time_s = s.time_s;
  o.stage_m = s.stage_m;
  o.zeta_y_m = m.beam_axis.dot(s.tip_m);
  o.zeta_z_m = m.normal_axis.dot(s.tip_m);
  o.particle_y_m = s.particle_m.x() - s.particle_start_m.x();
  o.particle_z_m = s.particle_m.y() - s.particle_start_m.y();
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
