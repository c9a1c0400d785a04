// The Nano Simulator as the slave (thesis Sec. 6.5, training mode): the
// physics engineers' pieces put together behind SlaveDevice.
//  - tip-sample force: physics::TipSampleLaw (surface forces out of contact,
//    the chosen contact model in contact; Maugis-Dugdale through its
//    tabulated fast path, physics/contact_md_table.hpp);
//  - cantilever: quasi-static point mass (physics::CantileverDynamics::settle;
//    f_r = 100-400 kHz is far above any loop rate, so the tip sits at its
//    equilibrium and jumps to the next branch at snap-in and pull-off);
//  - z stage: one axis of physics::PiezoStage (Eq. 5.8 with its closed-loop
//    PI + notch, LVDT resolution and noise; or open loop), run at its own
//    control rate inside advance();
//  - deflection electronics (Eq. 3.2): the amplified, noisy reading,
//    saturating at +-10 V; the controller sees F_s = k_c S V.
// The sample is flat, or a height map under the tip (tactile scans): the tip
// apex follows the surface the tip's shape can reach (the dilation, ERRATA
// "AFM imaging"), looked up bilinearly at the lateral position.
//
// Coordinates: z (stage) grows toward the sample, starting at mid-travel;
// the base gap (the gap of the undeflected tip, physics/force_curve.hpp)
// is gap0 - (z - z0) - (surface(x, y) - surface(x0, y0)).
#pragma once

#include <cstdint>
#include <memory>

#include "haptics/slave_device.hpp"
#include "physics/cantilever_dynamics.hpp"
#include "physics/deflection_electronics.hpp"
#include "physics/height_map.hpp"
#include "physics/params.hpp"
#include "physics/piezo_stage.hpp"
#include "physics/seeded_noise.hpp"
#include "physics/tip_sample_law.hpp"

namespace telenano::haptics {

struct NanoSimulatorOptions {
  physics::ContactModelKind contact_model = physics::ContactModelKind::md;
  double initial_gap_m = 10e-9;        // tip apex above the surface at the start
  std::uint64_t seed = 1;              // deflection and stage-sensor noise
  // Tactile mode: the surface the tip apex can reach (not owned; null = flat).
  const physics::HeightMap* surface = nullptr;
  double x0_m = 0, y0_m = 0;           // lateral start position over it
  // > 0: before teleoperation starts, approach quasi-statically until the
  // tip presses with this force (Sec. 6.7.2: "put in contact" first) [N].
  double preload_N = 0;
};

class NanoSimulatorSlave final : public SlaveDevice {
 public:
  // Throws telenano::InputError when the parameter set cannot make a model.
  NanoSimulatorSlave(const physics::Params& params, const NanoSimulatorOptions& options);

  const SlaveSpecs& specs() const override { return specs_; }
  SlaveSample read() noexcept override { return sample_; }
  void command_z(double z_m) noexcept override { z_reference_m_ = z_m; }
  void hold() noexcept override { z_reference_m_ = stage_.position_m(); }
  void set_xy(double x_m, double y_m) noexcept override;
  void advance(double t_s, double dt_s) noexcept override;
  SlaveTruth truth() const noexcept override { return truth_; }

  const physics::TipSampleLaw& law() const { return *law_; }
  double stage_position_m() const noexcept { return stage_.position_m(); }
  double base_gap_m() const noexcept;

 private:
  double surface_height_m(double x_m, double y_m) const noexcept;
  void settle_and_read() noexcept;
  void approach_to(double preload_N);

  SlaveSpecs specs_;
  std::unique_ptr<physics::TipSampleLaw> law_;
  physics::CantileverDynamics cantilever_;
  physics::CantileverState tip_;
  physics::DeflectionElectronicsParams electronics_;
  physics::StageAxis stage_;
  physics::SeededRandom noise_;
  const physics::HeightMap* surface_;
  double control_period_s_ = 5e-5, pending_s_ = 0;
  double k_c_, S_m_per_V_, noise_sigma_V_;
  double z0_m_ = 0, z_reference_m_ = 0, datum_m_ = 0;
  double x_m_ = 0, y_m_ = 0;
  double last_force_N_ = 0;
  SlaveSample sample_;
  SlaveTruth truth_;
};

}  // namespace telenano::haptics
