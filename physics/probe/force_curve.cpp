#include "physics/probe/force_curve.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "physics/core/error.hpp"
#include "physics/core/json.hpp"

namespace telenano::physics {

namespace {

struct Recorder {
  const CantileverMode& cantilever;
  const TipSampleForce& force;
  ForceCurve& curve;
  std::size_t max_points;

  bool in_contact(const CantileverState& s) const {
    return s.interaction.in_contact || s.gap_m <= force.contact_gap_m();
  }
  double load_N(const CantileverState& s, double z) const { return cantilever.stiffness_N_per_m * (s.gap_m - z); }
  void push(double t, double z, const CantileverState& s, bool retract) {
    if (curve.points.size() >= max_points)
      throw InputError("force curve: more than " + std::to_string(max_points) +
                       " points; use a larger step or a smaller travel");
    curve.points.push_back({t, z, s.gap_m, s.gap_m - z, load_N(s, z), retract, in_contact(s)});
  }
};

void validate(const CantileverMode& c, const TipSampleForce& f, const ForceCurveOptions& o) {
  const auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("force curve: " + what);
  };
  need(c.stiffness_N_per_m > 0 && c.resonance_Hz > 0 && c.quality_factor > 0,
       "cantilever stiffness, resonance and Q must be positive");
  need(o.step_m > 0 && std::isfinite(o.step_m), "step must be positive");
  need(o.speed_m_per_s > 0 && std::isfinite(o.speed_m_per_s), "speed must be positive");
  need(o.max_load_N > 0, "maximum load must be positive (compressive)");
  need(o.start_gap_m > f.contact_gap_m(), "the start gap must lie outside the contact distance a0");
  need(o.min_base_gap_m < o.start_gap_m, "the lowest base gap must be below the start gap");
  need((o.start_gap_m - o.min_base_gap_m) / o.step_m < 1e9, "step too small for the travel");
  need(o.max_substep_phase_rad >= 0 && o.tolerance_m > 0, "substep and tolerance must be positive");
}

// Quasi-static: branch following with the jumps located by bisection on z.
void run_quasi_static(const CantileverDynamics& dyn, const ForceCurveOptions& o, Recorder& rec, CantileverState s) {
  double z = o.start_gap_m, t = 0.0;
  rec.push(t, z, s, false);
  for (const bool retract : {false, true}) {
    while (true) {
      if (!retract && (rec.load_N(s, z) >= o.max_load_N || z <= o.min_base_gap_m)) break;
      if (retract && z >= o.start_gap_m) break;
      const double z_next = retract ? std::min(z + o.step_m, o.start_gap_m) : std::max(z - o.step_m, o.min_base_gap_m);
      CantileverState trial = s;
      const EquilibriumReport r = dyn.settle(rec.force, z_next, trial);
      if (!r.jumped) {
        t += std::abs(z_next - z) / o.speed_m_per_s;
        s = trial;
        z = z_next;
        rec.push(t, z, s, retract);
        continue;
      }
      // The branch ends in (z, z_next): bisect for the last base gap where
      // the tip still stays on it.
      double za = z, zb = z_next;
      CantileverState sa = s;
      for (int i = 0; i < 80 && std::abs(zb - za) > 1e-16 + 1e-13 * std::abs(za); ++i) {
        const double zm = 0.5 * (za + zb);
        CantileverState sm = sa;
        if (dyn.settle(rec.force, zm, sm).jumped) {
          zb = zm;
        } else {
          za = zm;
          sa = sm;
        }
      }
      CantileverState after = sa;
      if (!dyn.settle(rec.force, zb, after).jumped) {  // no jump after all: an ordinary point
        t += std::abs(zb - z) / o.speed_m_per_s;
        s = after;
        z = zb;
        rec.push(t, z, s, retract);
        continue;
      }
      t += std::abs(za - z) / o.speed_m_per_s;
      rec.push(t, za, sa, retract);
      t += std::abs(zb - za) / o.speed_m_per_s;
      rec.push(t, zb, after, retract);
      rec.curve.jumps.push_back({retract, za, sa.gap_m, after.gap_m, rec.load_N(sa, za), rec.load_N(after, zb),
                                 rec.in_contact(sa), rec.in_contact(after)});
      s = after;
      z = zb;
    }
  }
}

// Dynamic: the base moves at the given speed; Eq. 3.6 integrated.
// The oscillation periods a dynamic curve integrates (see max_periods).
double dynamic_periods(const CantileverMode& c, const ForceCurveOptions& o) {
  const double travel_m = 2.0 * (o.start_gap_m + o.max_load_N / c.stiffness_N_per_m);
  return c.resonance_Hz * travel_m / o.speed_m_per_s;
}

void run_dynamic(const CantileverDynamics& dyn, const ForceCurveOptions& o, Recorder& rec, CantileverState s) {
  const CantileverMode& c = dyn.params();
  if (const double periods = dynamic_periods(c, o); periods > o.max_periods)
    throw InputError("force curve: the dynamic curve would integrate about " + json::format_number(std::round(periods)) +
                     " oscillation periods (f0 " + json::format_number(c.resonance_Hz) + " Hz over " +
                     json::format_number(periods / c.resonance_Hz) + " s of travel at " +
                     json::format_number(o.speed_m_per_s) + " m/s), more than the " + json::format_number(o.max_periods) +
                     " a curve may take (about 60 integration substeps each); raise the speed, lower the resonance, "
                     "or use --mode quasi-static");
  DynamicStepOptions step_options;
  step_options.max_substep_phase_rad = o.max_substep_phase_rad;
  step_options.tolerance_m = o.tolerance_m;
  EnergyLedger& ledger = rec.curve.summary.energy;
  double z = o.start_gap_m, t = 0.0;
  const double stored_start = dyn.stored_energy_J(s, z);
  rec.push(t, z, s, false);
  bool jumping = false;
  int slow_points = 0;
  std::uint64_t substeps = 0;
  ForceCurveJump jump;
  for (const bool retract : {false, true}) {
    while (true) {
      if (!retract && (rec.load_N(s, z) >= o.max_load_N || z <= o.min_base_gap_m)) break;
      if (retract && z >= o.start_gap_m) break;
      const double z_next = retract ? std::min(z + o.step_m, o.start_gap_m) : std::max(z - o.step_m, o.min_base_gap_m);
      const double dt = std::abs(z_next - z) / o.speed_m_per_s;
      const CantileverState before = s;
      const DynamicStepReport report = dyn.step(rec.force, z, z_next, dt, s, step_options, &ledger);
      substeps += std::uint64_t(report.substeps) + std::uint64_t(report.rejected);
      if (substeps > o.max_total_substeps)
        throw InputError("force curve: the dynamic curve needs more than " + std::to_string(o.max_total_substeps) +
                         " integration substeps (the budget; stopped at base gap " + json::format_number(z) +
                         " m of the " + (retract ? "retract" : "approach") + "): the cantilever (f0 " +
                         json::format_number(c.resonance_Hz) + " Hz, Q " + json::format_number(c.quality_factor) +
                         ") rings for about Q/(pi f0) = " +
                         json::format_number(c.quality_factor / (std::numbers::pi * c.resonance_Hz)) +
                         " s after each jump; use --mode quasi-static, a lower Q or resonance, or a higher speed");
      t += dt;
      // Jumps of a dynamic curve: the tip moves much faster than the base
      // (|Δh| > 10 |Δz| between points) from the onset until it has been
      // slow for 20 points (the ring-down aliases in the samples).
      const bool fast = std::abs(s.gap_m - before.gap_m) > 10.0 * std::abs(z_next - z) + 1e-15;
      if (fast && !jumping) {
        jumping = true;
        jump = {retract, z, before.gap_m, 0, rec.load_N(before, z), 0, rec.in_contact(before), false};
      }
      slow_points = fast ? 0 : slow_points + 1;
      z = z_next;
      rec.push(t, z, s, retract);
      if (jumping && (slow_points >= 20 || retract != jump.retract)) {
        jumping = false;
        jump.h_after_m = s.gap_m;
        jump.F_after_N = rec.load_N(s, z);
        jump.contact_after = rec.in_contact(s);
        rec.curve.jumps.push_back(jump);
      }
    }
  }
  rec.curve.summary.stored_energy_change_J = dyn.stored_energy_J(s, z) - stored_start;
  rec.curve.summary.hysteresis_J = ledger.actuator_work_J;
}

void summarize(ForceCurve& c, bool quasi_static, double contact_gap_m) {
  ForceCurveSummary& m = c.summary;
  // The jump to contact: the first approach jump toward the sample that
  // lands in or next to contact (h ≤ 2 a0: a Lennard-Jones law stops the tip
  // just short of a0; a meniscus snaps it in from far away, which is not it).
  for (const ForceCurveJump& j : c.jumps)
    if (!j.retract && !j.contact_before && j.h_after_m < j.h_before_m && j.h_after_m <= 2.0 * contact_gap_m) {
      m.jump_in_z_m = j.z_m;
      m.jump_in_gap_m = j.h_before_m;
      break;
    }
  m.max_load_N = -1e300;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const ForceCurvePoint& p = c.points[i];
    if (p.F_N > m.max_load_N) m.max_load_N = p.F_N;
    if (!p.retract) m.turnaround_z_m = p.z_m;
    if (p.retract && (std::isnan(m.pulloff_N) || p.F_N < m.pulloff_N)) {
      m.pulloff_N = p.F_N;
      m.pulloff_z_m = p.z_m;
    }
    if (i > 0 && quasi_static) m.hysteresis_J -= 0.5 * (p.F_N + c.points[i - 1].F_N) * (p.z_m - c.points[i - 1].z_m);
  }
  m.contact_slope_N_per_m = unloading_slope_N_per_m(c);
}

}  // namespace

double base_gap_for_equilibrium_m(double k, double gap_m, double force_N) { return gap_m - force_N / k; }

double unloading_slope_N_per_m(const ForceCurve& c, double low, double high) {
  double fmax = 0;
  for (const ForceCurvePoint& p : c.points) fmax = std::max(fmax, p.F_N);
  double sz = 0, sf = 0, szz = 0, szf = 0;
  std::size_t n = 0;
  for (const ForceCurvePoint& p : c.points) {
    if (!p.retract || !p.in_contact || p.F_N < low * fmax || p.F_N > high * fmax) continue;
    sz += p.z_m;
    sf += p.F_N;
    szz += p.z_m * p.z_m;
    szf += p.z_m * p.F_N;
    ++n;
  }
  if (n < 3) return kNoValue;
  const double mz = sz / n, var = szz / n - mz * mz;
  return var > 0 ? -(szf / n - mz * sf / n) / var : kNoValue;  // −dF/dz
}

ForceCurve simulate_force_curve(const CantileverMode& cantilever, const TipSampleForce& force,
                                const ForceCurveOptions& o) {
  validate(cantilever, force, o);
  const CantileverDynamics dyn(cantilever);
  ForceCurve curve;
  curve.points.reserve(static_cast<std::size_t>(std::min(2.5 * (o.start_gap_m - o.min_base_gap_m) / o.step_m, 1e6)));
  Recorder rec{cantilever, force, curve, o.max_points};
  // Start at rest at equilibrium, coming from far away.
  CantileverState s;
  s.gap_m = o.start_gap_m;
  s.interaction = force.initial_state(o.start_gap_m);
  dyn.settle(force, o.start_gap_m, s);
  if (o.mode == ForceCurveMode::quasi_static)
    run_quasi_static(dyn, o, rec, s);
  else
    run_dynamic(dyn, o, rec, s);
  summarize(curve, o.mode == ForceCurveMode::quasi_static, force.contact_gap_m());
  return curve;
}

}  // namespace telenano::physics
