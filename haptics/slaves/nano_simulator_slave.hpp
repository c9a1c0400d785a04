// The Nano Simulator as the slave (thesis Sec. 6.5, training mode): the
// physics engineers' z axis, physics::ProbeSimulator, behind SlaveDevice:
//  - tip-sample force: physics::TipSampleLaw (surface forces out of contact,
//    the chosen contact model in contact; Maugis-Dugdale through its
//    tabulated fast path, physics/contact/contact_md_table.hpp);
//  - cantilever: quasi-static point mass (f_r = 100-400 kHz is far above any
//    loop rate: the tip sits at its equilibrium and jumps to the next branch
//    at snap-in and pull-off);
//  - the XYZ piezo stage (Eq. 3.7/5.8, closed-loop PI + notch with LVDT
//    resolution and noise, or open loop) at its own control rate;
//  - deflection electronics (Eq. 3.2): the amplified, noisy reading,
//    saturating at +-10 V; the controller sees F_s = k_c S V.
// The sample is flat, or a height map under the tip (tactile scans): the tip
// apex follows the surface the tip's shape can reach (the dilation, ERRATA
// "AFM imaging"), looked up bilinearly where the lateral stage actually is.
// This class adds the sample, the automatic approach (preload) and the
// SlaveDevice view.
//
// Coordinates: z (= x_s) grows toward the sample; the stage starts at
// mid-travel in z (room to retract) and in x, y over the sample point (x0, y0).
#pragma once

#include <cstdint>
#include <memory>

#include "haptics/slaves/slave_device.hpp"
#include "physics/core/height_map.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/probe_simulator.hpp"

namespace telenano::haptics {

struct NanoSimulatorOptions {
  physics::ContactModelKind contact_model = physics::ContactModelKind::md;
  double initial_gap_m = 10e-9;        // tip apex above the surface at the start
  std::uint64_t seed = 1;              // deflection and stage-sensor noise
  // Tactile mode: the surface the tip apex can reach (not owned; null = flat).
  const core::HeightMap* surface = nullptr;
  double x0_m = 0, y0_m = 0;           // lateral start position over it
  // > 0: before teleoperation starts, approach quasi-statically until the
  // tip presses with this force (Sec. 6.7.2: "put in contact" first) [N].
  double preload_N = 0;
  // The deflection sensor sees the first mode's thermal motion at the set's
  // temperature_K (physics/probe/thermal_mode.hpp; for the rig simulations
  // and the thermal calibration). Off by default.
  bool thermal_noise = false;
};

class NanoSimulatorSlave final : public SlaveDevice {
 public:
  // Throws telenano::InputError when the parameter set cannot make a model.
  NanoSimulatorSlave(const physics::Params& params, const NanoSimulatorOptions& options);

  const SlaveSpecs& specs() const override { return specs_; }
  SlaveSample read() noexcept override { return sample_; }
  void command_z(double z_m) noexcept override { z_reference_m_ = z_m; }
  void hold() noexcept override { z_reference_m_ = probe_.truth().stage_position_m; }
  void set_xy(double x_m, double y_m) noexcept override;
  // The stage's own references in stage coordinates (each axis 0..range,
  // z toward the sample), as a D/A board drives the stage controller.
  void command_stage(double x_m, double y_m, double z_m) noexcept;
  // A fast burst of the sensed deflection [m] (ProbeSimulator::deflection_burst_m).
  void deflection_burst_m(double dt_s, std::size_t n, double* out_m) noexcept { probe_.deflection_burst_m(dt_s, n, out_m); }
  void advance(double t_s, double dt_s) noexcept override;
  SlaveTruth truth() const noexcept override { return truth_; }
  // A burst of the deflection through the set's electronics, the stage held;
  // the simulated time then moves on by n / rate_hz.
  double deflection_burst(double rate_hz, std::size_t n, std::vector<double>& volts_out) override;

  const physics::ProbeSimulator& probe() const { return probe_; }
  double stage_position_m() const noexcept { return probe_.truth().stage_position_m; }

 private:
  double surface_height_m(double x_m, double y_m) const noexcept;
  void read_out() noexcept;
  void approach_to(double preload_N);

  SlaveSpecs specs_;
  physics::ProbeSimulator probe_;
  const core::HeightMap* surface_;
  double k_c_, S_m_per_V_;
  double z_reference_m_ = 0;
  double x_ref_m_ = 0, y_ref_m_ = 0;      // lateral references, sample coordinates
  double offset_x_m_ = 0, offset_y_m_ = 0; // stage = sample + offset
  SlaveSample sample_;
  SlaveTruth truth_;
};

}  // namespace telenano::haptics
