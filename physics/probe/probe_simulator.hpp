// The z axis of the Nano Simulator in one object, for the real-time loop:
// the piezo stage (Eq. 3.7/5.8, closed-loop PI, LVDT noise) carrying the
// cantilever base, the cantilever (quasi-static equilibrium or Eq. 3.6
// dynamics) against the tip–sample law of a parameter set, and the deflection
// electronics (Eq. 3.2, ±10 V). One step() per loop tick; no allocation, no
// exceptions after construction.
//
// Geometry: the stage position x_s grows toward the sample (the thesis' x_s
// of Sec. 5.4.1); with the stage at x_s and the surface at height s(x, y)
// under the tip, the base gap (the gap the undeflected tip would have) is
// z = initial_gap − x_s − s. The force F_s = k_c ζ is the force the tip
// applies to the sample, > 0 pushing (ERRATA conventions); it loads the
// stage as in Eq. 5.8 (τ_s − F_s).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "physics/core/seeded_random.hpp"
#include "physics/forces/tip_sample_law.hpp"
#include "physics/probe/cantilever_dynamics.hpp"
#include "physics/probe/deflection_electronics.hpp"
#include "physics/probe/thermal_mode.hpp"
#include "physics/stage/piezo_stage.hpp"

namespace telenano::physics {

enum class CantileverStepping { quasi_static, dynamic };

struct ProbeSimulatorOptions {
  ContactModelKind model = ContactModelKind::md;
  CantileverStepping stepping = CantileverStepping::quasi_static;
  double initial_gap_m = 0.6e-6;  // base gap at x_s = 0 on a flat at height 0 (Sec. 6.7.1: H = 0.6 µm)
  std::uint64_t seed = 1;         // stage and deflection noise
  // > 0: the deflection sensor also sees the first mode's thermal motion at
  // this temperature (physics/probe/thermal_mode.hpp); 0: none.
  double temperature_K = 0;
};

struct ProbeReading {
  double stage_measured_m = 0;     // x_s as the LVDT reads it (10 nm steps, noise)
  double deflection_V = 0;         // amplifier output (Eq. 3.2), clipped
  bool deflection_saturated = false;
  double force_from_reading_N = 0; // k_c S V: what the rig would compute
};

struct ProbeTruth {
  double stage_position_m = 0;  // actual x_s
  double base_gap_m = 0;        // z
  double gap_m = 0;             // h (≤ a0: contact)
  double deflection_m = 0;      // ζ
  double force_N = 0;           // F_s = k_c ζ
  bool in_contact = false;
  bool meniscus = false;
  int jumps = 0;                // quasi-static branch changes so far
  int substep_limit_hits = 0;   // dynamic steps that fell back to equilibrium
  double thermal_deflection_m = 0;  // the thermal mode's part of the sensed deflection (0 without)
};

class ProbeSimulator {
 public:
  // Throws telenano::InputError when the parameter set or model is refused.
  ProbeSimulator(const Params& params, const ProbeSimulatorOptions& options = {});

  // Stage at rest at x_s = stage_z_m (and x, y), the tip at equilibrium.
  void reset(double stage_z_m, double x_m = 50e-6, double y_m = 50e-6, double surface_height_m = 0.0) noexcept;
  // One tick: the stage follows its references for dt, the base gap follows
  // the stage, the cantilever follows the base.
  void step(double dt_s, double z_reference_m, double x_reference_m, double y_reference_m,
            double surface_height_m = 0.0) noexcept;
  void step(double dt_s, double z_reference_m) noexcept { step(dt_s, z_reference_m, xy_[0], xy_[1], surface_); }

  // A burst of n sensed deflections [m] dt apart with the stage held where
  // it is (the equilibrium fixed, the thermal mode sampled at the burst's
  // rate; no electronics): a fast acquisition such as the thermal
  // calibration's. The simulated time does not advance (step() after it).
  void deflection_burst_m(double dt_s, std::size_t n, double* out_m) noexcept;
  // The same through the set's electronics (Eq. 3.2, noise, saturation) [V].
  void deflection_burst_V(double dt_s, std::size_t n, double* out_V) noexcept;

  ProbeReading reading() const noexcept { return reading_; }
  const ProbeTruth& truth() const noexcept { return truth_; }
  Eigen::Vector3d stage_position_m() const noexcept { return stage_.position_m(); }
  // The LVDT readings of all three axes (the z one is reading().stage_measured_m).
  Eigen::Vector3d stage_measured_m() const noexcept { return stage_.measured_m(); }
  const TipSampleLaw& law() const noexcept { return law_; }
  const CantileverDynamics& cantilever() const noexcept { return cantilever_; }
  const DeflectionElectronicsParams& electronics() const noexcept { return electronics_; }

 private:
  void update_outputs() noexcept;
  void step_thermal(double dt_s) noexcept;
  TipSampleLaw law_;
  CantileverDynamics cantilever_;
  DeflectionElectronicsParams electronics_;
  PiezoStage stage_;
  ProbeSimulatorOptions options_;
  CantileverState state_;
  core::SeededRandom noise_;
  ThermalMode thermal_;
  double noise_pp_V_ = 0;
  double base_gap_m_ = 0;
  double surface_ = 0;
  double xy_[2] = {50e-6, 50e-6};
  ProbeReading reading_;
  ProbeTruth truth_;
};

}  // namespace telenano::physics
