// Approach–retract force curves (Sec. 3.1 Fig. 3.2, Sec. 6.4.5 Figs. 6.8–
// 6.12): the cantilever base moves toward a flat sample, the tip indents it
// up to a maximum load, and the base moves back. Nothing about the curve is
// drawn in: the jump to contact, the contact slope, the adhesion hysteresis
// and the pull-off all come from the cantilever (k_c, m_c*, Q_c) meeting the
// tip–sample force law.
//
//  - quasi-static: at every base position the tip sits at the equilibrium it
//    reaches by gradient flow from where it was (CantileverDynamics::settle),
//    so it follows its branch until the branch ends; the base position where
//    a branch ends is then located by bisection to ~1e-15 m, and the curve
//    gets two points at that z (before and after the jump).
//  - dynamic: the base moves at the given speed and the point-mass
//    cantilever (Eq. 3.6) is integrated (CantileverDynamics::step), with the
//    energy terms accumulated so the work done can be checked against the
//    stored and dissipated energy.
//
// Coordinates: z is the base gap (the gap the undeflected tip apex would
// have), h the tip gap, ζ = h − z the deflection, F = k_c ζ the force the
// cantilever measures (Eq. 3.1; + repulsive, ERRATA).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "physics/forces/tip_sample_force.hpp"
#include "physics/probe/cantilever.hpp"
#include "physics/probe/cantilever_dynamics.hpp"

namespace telenano::physics {

enum class ForceCurveMode { quasi_static, dynamic };

struct ForceCurveOptions {
  ForceCurveMode mode = ForceCurveMode::quasi_static;
  double start_gap_m = 30e-9;      // base gap at the start and the end
  double max_load_N = 50e-9;       // turn around when k_c ζ reaches this
  double min_base_gap_m = -1e-6;   // ... or when the base gap reaches this
  double speed_m_per_s = 1e-6;     // base speed (time axis; the dynamics in dynamic mode)
  double step_m = 5e-12;           // base step between curve points
  // Dynamic mode: longest substep as a phase of the local oscillation, 0 for
  // none. The energy ledger integrates by Simpson's rule per substep, so it
  // is accurate (~1e-5) only with a cap (0.3 rad); the curve itself is not
  // affected, and the cap costs ~15× the time.
  double max_substep_phase_rad = 0.0;
  double tolerance_m = 1e-15;      // dynamic: local error bound per substep
  std::size_t max_points = 4'000'000;
  // Dynamic: the work a curve may take. The integration resolves the
  // cantilever's oscillation over the whole travel, ~60 substeps a period
  // (thesis-6.3.4: 150 kHz over 53 ms, 7 900 periods, 0.47 M substeps), so
  // the work is known before it starts: f0 x travel / speed periods, with the
  // travel estimated as 2 (start gap + max load / k_c). A curve of more than
  // max_periods (f0 = 10 MHz: 5e5, an hour) is refused at once, saying why;
  // max_total_substeps stops anything the estimate missed.
  double max_periods = 1e5;
  std::uint64_t max_total_substeps = 20'000'000;
};

struct ForceCurvePoint {
  double t_s = 0, z_m = 0, h_m = 0, zeta_m = 0, F_N = 0;
  bool retract = false;
  bool in_contact = false;
};

// A discontinuity of the curve: the tip left its branch.
struct ForceCurveJump {
  bool retract = false;
  double z_m = 0;
  double h_before_m = 0, h_after_m = 0;
  double F_before_N = 0, F_after_N = 0;
  bool contact_before = false, contact_after = false;
};

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct ForceCurveSummary {
  // Base gap of the jump to contact: the approach jump that lands closest to
  // the sample (NaN: none, e.g. a cantilever stiffer than every gradient).
  double jump_in_z_m = kNoValue;
  double jump_in_gap_m = kNoValue;    // tip gap just before it
  double pulloff_N = kNoValue;        // most attractive force on the retract branch (< 0)
  double pulloff_z_m = kNoValue;      // base gap where it occurs
  double contact_slope_N_per_m = kNoValue;  // −dF/dz fitted to the upper half of the unloading curve (> 0)
  // −∮ F dz: the energy the stage puts into the cycle (quasi-static: from
  // the curve's points; dynamic: the stage work of the energy ledger, since
  // the points alias the ringing after a jump).
  double hysteresis_J = 0;
  double max_load_N = 0;
  double turnaround_z_m = 0;
  // Dynamic mode: the energy terms, and the stored energy at the end minus the start.
  EnergyLedger energy;
  double stored_energy_change_J = 0;
};

struct ForceCurve {
  std::vector<ForceCurvePoint> points;
  std::vector<ForceCurveJump> jumps;
  ForceCurveSummary summary;
};

// Throws telenano::InputError for inconsistent options (non-positive step or
// speed, start gap inside the interaction's contact distance, ...).
ForceCurve simulate_force_curve(const CantileverMode& cantilever, const TipSampleForce& force,
                                const ForceCurveOptions& options);

// The stiffness of the unloading curve, −dF/dz (> 0: the force falls as the
// base gap opens), by least squares over the retract points in contact whose
// force lies in [low, high] × the maximum load (NaN if fewer than 3).
double unloading_slope_N_per_m(const ForceCurve& curve, double low_fraction = 0.5, double high_fraction = 1.0);

// The equilibrium curve of a force law: for each tip gap h, the base gap z
// = h − F(h)/k_c (all branches, stable or not). Handy for plots and tests.
double base_gap_for_equilibrium_m(double stiffness_N_per_m, double gap_m, double force_N);

}  // namespace telenano::physics
