#include "physics/probe/cantilever_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/numerics/matrix_exponential.hpp"

namespace telenano::physics {

namespace {

// Length unit of the dimensionless substep (the matrix exponential is taken
// on O(1) entries: lengths in nm, time in 1/ω_r).
constexpr double kLength_m = 1e-9;

bool finite(double x) { return std::isfinite(x); }

}  // namespace

CantileverDynamics::CantileverDynamics(const CantileverMode& p)
    : params_(p),
      mass_kg_(effective_mass_kg(p)),
      damping_(physics::damping_N_s_per_m(p)),
      omega_(2.0 * std::numbers::pi * p.resonance_Hz) {}

double CantileverDynamics::stored_energy_J(const CantileverState& s, double base_gap_m) const noexcept {
  const double zeta = s.gap_m - base_gap_m;
  return 0.5 * mass_kg_ * s.gap_rate_m_per_s * s.gap_rate_m_per_s + 0.5 * params_.stiffness_N_per_m * zeta * zeta;
}

DynamicStepReport CantileverDynamics::step(const TipSampleForce& force, double base_start_m, double base_end_m,
                                           double dt_s, CantileverState& state, const DynamicStepOptions& opt,
                                           EnergyLedger* ledger) const noexcept {
  DynamicStepReport report;
  if (!(dt_s > 0.0)) return report;
  const double k = params_.stiffness_N_per_m, m = mass_kg_, c = damping_, w = omega_;
  const double base_rate = (base_end_m - base_start_m) / dt_s;  // ż, constant over the step
  const double min_substep = 1e-9 / params_.resonance_Hz;
  const double cap = opt.max_substep_s > 0.0 ? std::min(opt.max_substep_s, dt_s) : dt_s;

  double h_sub = state.next_substep_s > 0.0 ? std::min(state.next_substep_s, cap) : cap;
  double elapsed = 0.0;
  InteractionSample f0 = force.evaluate(state.gap_m, state.interaction);

  while (elapsed < dt_s) {
    const double remaining = dt_s - elapsed;
    if (report.substeps + report.rejected >= opt.max_substeps) {
      // Out of budget: a large leap through a nonlinear region could blow
      // up, so the tip goes to its quasi-static equilibrium at the step's
      // end instead (at rest, flagged; the energy ledger is not updated).
      report.substep_limit_hit = true;
      settle(force, base_end_m, state);
      state.gap_rate_m_per_s = base_rate;
      break;
    }
    bool force_accept = false;
    double sub = std::min(h_sub, remaining);
    if (opt.max_substep_phase_rad > 0.0) {
      const double w_local = std::sqrt(std::max(k, k - f0.gradient_N_per_m) / m);
      sub = std::min(sub, opt.max_substep_phase_rad / w_local);
    }
    if (remaining - sub < 1e-6 * sub) sub = remaining;  // no sliver at the end
    if (sub <= min_substep) force_accept = true;

    // Linear ODE of the substep in x = h − h_n (dimensionless: x/ℓ, ẋ/(ℓω),
    // s = ω t), with the force linearised about (x_ref, F_ref, F'_ref):
    //   x'' = −(1 − F'/k) x − (c + b)/(m ω) x' + b0 + b1 s,
    //   b0 = ((z0 − h_n) + (c ż + F_ref − F' x_ref)/k)/ℓ,  b1 = ż/(ℓ ω).
    const double z0 = base_start_m + base_rate * elapsed;
    const Eigen::Vector4d y0(0.0, state.gap_rate_m_per_s / (kLength_m * w), 0.0, 1.0);
    const auto solve = [&](const InteractionSample& ref, double x_ref, Eigen::Vector4d& y_mid, Eigen::Vector4d& y_end) {
      Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
      a(0, 1) = 1.0;
      a(1, 0) = -(1.0 - ref.gradient_N_per_m / k);
      a(1, 1) = -(c + std::max(0.0, ref.damping_N_s_per_m)) / (m * w);
      a(1, 2) = base_rate / (kLength_m * w);
      a(1, 3) = ((z0 - state.gap_m) + (c * base_rate + ref.force_N - ref.gradient_N_per_m * x_ref) / k) / kLength_m;
      a(2, 3) = 1.0;
      const Eigen::Matrix4d half = matrix_exponential(a * (0.5 * w * sub));
      y_mid = half * y0;
      y_end = half * y_mid;
    };
    // Predictor: linearised at the start (exponential Rosenbrock–Euler).
    Eigen::Vector4d yp_mid, yp_end;
    solve(f0, 0.0, yp_mid, yp_end);
    const double hp_mid = state.gap_m + kLength_m * yp_mid(0);
    const InteractionSample fp_mid = force.evaluate(hp_mid, force.advance(state.interaction, hp_mid));
    // Corrector: linearised at the predicted midpoint (an exponential
    // midpoint rule: second order and time-symmetric, so the energy of an
    // oscillation in a nonlinear contact does not drift).
    Eigen::Vector4d y_mid, y_end;
    solve(fp_mid, kLength_m * yp_mid(0), y_mid, y_end);
    const double h_mid = state.gap_m + kLength_m * y_mid(0), v_mid = kLength_m * w * y_mid(1);
    const double h_end = state.gap_m + kLength_m * y_end(0), v_end = kLength_m * w * y_end(1);
    const InteractionState s_mid = force.advance(state.interaction, h_mid);
    const InteractionState s_end = force.advance(s_mid, h_end);
    const InteractionSample f_mid = force.evaluate(h_mid, s_mid);
    const InteractionSample f_end = force.evaluate(h_end, s_end);
    const double b_int = std::max(0.0, fp_mid.damping_N_s_per_m);

    // Local error: the predictor–corrector difference (the predictor's
    // error, an upper bound for the corrector's), in position and in
    // velocity over the local oscillation frequency.
    const double w_loc = std::sqrt(std::max(k, k - fp_mid.gradient_N_per_m) / m);
    const double err = std::max(kLength_m * std::abs(y_end(0) - yp_end(0)),
                                kLength_m * w * std::abs(y_end(1) - yp_end(1)) / w_loc);
    const bool ok = finite(h_end) && finite(v_end) && finite(f_end.force_N) && finite(f_mid.force_N) && finite(err);

    if (!ok && force_accept) {
      report.fault = true;  // nothing usable: keep the last good state
      break;
    }
    if (ok && (err <= opt.tolerance_m || force_accept)) {
      if (ledger) {
        // Simpson's rule over the substep, with the actual forces.
        const double zeta0 = state.gap_m - z0, zeta_mid = h_mid - (z0 + base_rate * 0.5 * sub),
                     zeta_end = h_end - (z0 + base_rate * sub);
        const double zr0 = state.gap_rate_m_per_s - base_rate, zr_mid = v_mid - base_rate,
                     zr_end = v_end - base_rate;
        const auto simpson = [sub](double a0, double am, double a1) { return sub * (a0 + 4.0 * am + a1) / 6.0; };
        ledger->actuator_work_J -= simpson((k * zeta0 + c * zr0) * base_rate, (k * zeta_mid + c * zr_mid) * base_rate,
                                           (k * zeta_end + c * zr_end) * base_rate);
        ledger->interaction_work_J += simpson(f0.force_N * state.gap_rate_m_per_s, f_mid.force_N * v_mid,
                                              f_end.force_N * v_end);
        ledger->damping_loss_J += simpson(c * zr0 * zr0, c * zr_mid * zr_mid, c * zr_end * zr_end);
        ledger->interaction_damping_loss_J +=
            simpson(b_int * state.gap_rate_m_per_s * state.gap_rate_m_per_s, b_int * v_mid * v_mid,
                    b_int * v_end * v_end);
      }
      state.gap_m = h_end;
      state.gap_rate_m_per_s = v_end;
      state.interaction = s_end;
      f0 = f_end;
      elapsed += sub;
      ++report.substeps;
      const double grow = err > 0.0 ? 0.9 * std::cbrt(opt.tolerance_m / err) : 4.0;
      const double proposal = std::clamp(sub * std::clamp(grow, 0.2, 4.0), min_substep, cap);
      // A substep cut short by the end of the step says little about the
      // next one: keep the larger of the two proposals then.
      h_sub = sub < h_sub ? std::max(h_sub, proposal) : proposal;
    } else {
      ++report.rejected;
      const double shrink = ok && err > 0.0 ? 0.9 * std::cbrt(opt.tolerance_m / err) : 0.1;
      h_sub = std::max(min_substep, sub * std::clamp(shrink, 0.05, 0.5));
    }
  }
  state.next_substep_s = h_sub;
  return report;
}

EquilibriumReport CantileverDynamics::settle(const TipSampleForce& force, double z, CantileverState& state,
                                             const EquilibriumOptions& opt) const noexcept {
  EquilibriumReport rep;
  const double k = params_.stiffness_N_per_m;
  const double a0 = force.contact_gap_m();
  state.gap_rate_m_per_s = 0.0;

  // G(h) = k (h − z) − F(h): the net force pulling the tip back, its root
  // the equilibrium, G' = k − F' > 0 on a stable branch.
  struct Point {
    double h, g, gp;
    InteractionState s;
  };
  const auto eval = [&](double h, const InteractionState& s) {
    const InteractionSample f = force.evaluate(h, s);
    ++rep.evaluations;
    return Point{h, k * (h - z) - f.force_N, k - f.gradient_N_per_m, s};
  };
  // Largest march step: a small fraction of the distance to the contact
  // point (the force laws change on that scale), at least 1 pm.
  const auto max_march = [&](double h) { return std::max(1e-12, 0.02 * (std::abs(h - a0) + 1e-10)); };

  Point p0 = eval(state.gap_m, state.interaction);
  if (!finite(p0.g)) return rep;
  if (p0.g == 0.0) {
    rep.converged = true;
    return rep;
  }
  const double dir = p0.g > 0.0 ? -1.0 : 1.0;  // downhill: dh/dt = −G
  const bool positive = p0.g > 0.0;

  // March downhill until G changes sign. The first trial is 1.5 Newton
  // steps when the branch is locally stable; then the step doubles.
  double step = p0.gp > 0.0 ? 1.5 * std::abs(p0.g) / p0.gp : 1e-13;
  step = std::clamp(step, 1e-16, max_march(p0.h));
  Point lo = p0, hi = p0;
  bool bracketed = false;
  constexpr double kMinStep_m = 1e-15;
  while (rep.evaluations < opt.max_evaluations) {
    const double h = lo.h + dir * step;
    const Point p = eval(h, force.advance(lo.s, h));
    if (!finite(p.g)) return rep;
    if ((p.g > 0.0) != positive || p.g == 0.0) {
      hi = p;
      bracketed = true;
      break;
    }
    if (std::abs(p.g) > std::abs(lo.g) && !rep.jumped) {
      // |G| grew: either the branch is gone (a fold or a jump of the force)
      // or the step skipped a stable root and the unstable one behind it.
      // Retry from lo with smaller steps; only if |G| grows even for a
      // vanishing step is the branch really gone.
      if (step > kMinStep_m) {
        step = std::max(kMinStep_m, 0.25 * step);
        continue;
      }
      rep.jumped = true;
    }
    lo = p;
    step = std::min(2.0 * step, max_march(p.h));
  }
  if (!bracketed) {
    state.gap_m = lo.h;
    state.interaction = lo.s;
    return rep;
  }

  // Safeguarded Newton inside [lo, hi] (lo keeps the starting sign). The
  // state of a trial point is advanced from lo's, so a root that sits on a
  // jump of the force law is found as the jump's position.
  int newton_in_a_row = 0;
  bool newton_converged = false;
  while (std::abs(hi.h - lo.h) > opt.tolerance_m && hi.g != 0.0 && rep.evaluations < opt.max_evaluations) {
    const Point& best = std::abs(lo.g) < std::abs(hi.g) ? lo : hi;
    double x = best.gp > 0.0 ? best.h - best.g / best.gp : 0.5 * (lo.h + hi.h);
    const double l = std::min(lo.h, hi.h), u = std::max(lo.h, hi.h);
    // Newton inside the bracket, but bisect when it leaves the bracket or
    // has had three tries in a row (it must not crawl along one side).
    const bool newton = x > l && x < u && newton_in_a_row < 3;
    if (!newton) x = 0.5 * (lo.h + hi.h);
    newton_in_a_row = newton ? newton_in_a_row + 1 : 0;
    const bool tiny_step = newton && std::abs(x - best.h) <= opt.tolerance_m;
    const Point p = eval(x, force.advance(lo.s, x));
    if (!finite(p.g)) break;
    if ((p.g > 0.0) == positive && p.g != 0.0)
      lo = p;
    else
      hi = p;
    if (tiny_step) {  // Newton has converged onto a smooth root
      newton_converged = true;
      break;
    }
  }
  const Point& root = hi.g == 0.0 ? hi : (newton_converged && std::abs(hi.g) < std::abs(lo.g) ? hi : lo);
  state.gap_m = root.h;
  state.interaction = root.s;
  rep.converged = true;
  return rep;
}

}  // namespace telenano::physics
