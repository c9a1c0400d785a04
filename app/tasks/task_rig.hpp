// The slave side of the task-based interface (thesis Sec. 7.5.2): an XYZ
// stage carrying the sample under a fixed cantilever, with the deflection
// electronics as the only force sensor (Sec. 7.5.3: only zeta_z is
// measurable). TaskRig is what the tasks T1-T3 (app/tasks/push_tasks.hpp)
// drive; VirtualTaskRig is the Nano Simulator standing in for the rig.
//
// Frames. World (stage) frame: the stage position X (x, y; z toward the
// sample as physics/probe/probe_simulator.hpp has it). The sample moves with the
// stage: the sample point under the tip is q_tip = q_tip0 - (X - X_c), with
// q_tip0 the point under the tip when the stage is at its centre X_c. The
// sample frame is the virtual sample's (physics/imaging/virtual_sample.hpp) and its
// axes are the stage's.
//
// The virtual rig:
//  - z: physics::ProbeSimulator (z stage, cantilever against the tip-sample
//    law, electronics) over the height of the sample under the tip (the
//    substrate plane, or a particle's cap if the tip is above one);
//  - xy: a physics::PiezoStage of the set (closed-loop PI, LVDT noise);
//  - particles: while the tip is below a particle's top and within the
//    contact distance of the pushing model, the particle is in contact and
//    the pushing simulator (physics/pushing/push_simulator.hpp, Eq. 7.11) runs along
//    the stage motion at the push's direction to the cantilever (phi of
//    push_direction_rad: torsion and lateral bending for pushes across the
//    beam), its zeta_z adding to the measured deflection. In the
//    sample plane the particle moves with the tip while the push direction
//    lies inside the tip's friction cone around the contact normal (offset
//    contacts stay offset); outside it, the contact slides and the particle
//    goes along the edge of the cone (the classic quasi-static pusher-slider
//    rule for a body on an isotropic support). Contact ends when the tip
//    rises above the particle, the stage backs off or the particle slides
//    off the tip.
// step() allocates nothing and throws nothing once the push models exist
// (one per particle radius, built at construction).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "physics/core/height_map.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/scene.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/imaging/afm_imaging.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/probe_simulator.hpp"
#include "physics/pushing/push_simulator.hpp"
#include "physics/stage/piezo_stage.hpp"

namespace telenano::tasks {

struct TaskRigReading {
  double time_s = 0;
  Eigen::Vector3d stage_m = Eigen::Vector3d::Zero();  // LVDT readings x, y, z
  double deflection_V = 0;                            // amplifier output
  bool saturated = false;
};

class TaskRig {
 public:
  virtual ~TaskRig() = default;
  // Advance by dt with the stage following `reference` (x, y, z).
  virtual void step(double dt_s, const Eigen::Vector3d& reference_m) noexcept = 0;
  virtual TaskRigReading read() const noexcept = 0;
  virtual double scale_m_per_V() const noexcept = 0;     // S of Eq. 3.2
  virtual double saturation_V() const noexcept = 0;      // +-10 V (Sec. 7.5.4)
  virtual double noise_pp_V() const noexcept = 0;        // deflection noise
};

struct RigParticle {
  Eigen::Vector2d center_m{0, 0};  // sample frame
  double radius_m = 0;
};

struct VirtualRigConfig {
  physics::Params params;                       // the rig's true set
  physics::PushOptions push_options{.condense_lateral = true};  // real time: every leg in its (s, z) plane
  std::vector<RigParticle> particles;
  core::Plane substrate;                     // z = a + bx x + by y (sample frame, absolute x, y)
  Eigen::Vector2d tip_over_sample_m{0, 0};      // q_tip0
  Eigen::Vector2d stage_center_m{50e-6, 50e-6}; // X_c
  double start_height_m = 4e-6;                 // tip apex above the substrate at z = 0
  // The beam's direction from the tip toward its base on the sample (0
  // toward -y, 90 toward +x: app/vision/om_camera.hpp); each push is
  // simulated at its direction's phi to it (physics::push_direction_rad).
  double cantilever_angle_deg = 0;
  std::uint64_t seed = 1;
};

// What only the simulator knows.
struct RigContact {
  int particle = -1;                         // -1: no contact
  Eigen::Vector2d direction{1, 0};           // push direction on the sample
  double push_direction_rad = 0;             // phi: that direction to the cantilever (the model's push)
  Eigen::Vector2d stage_at_contact_m{0, 0};
  double travel_m = 0;                       // stage travel along the push since contact
  physics::PushSample sample;                // the pushing simulator's view
  bool sliding_on_tip = false;               // outside the friction cone in the plane
};

class VirtualTaskRig final : public TaskRig {
 public:
  // Throws telenano::InputError for a set the models refuse.
  explicit VirtualTaskRig(const VirtualRigConfig& config);

  void step(double dt_s, const Eigen::Vector3d& reference_m) noexcept override;
  TaskRigReading read() const noexcept override { return reading_; }
  double scale_m_per_V() const noexcept override;
  double saturation_V() const noexcept override;
  double noise_pp_V() const noexcept override;

  // Truth.
  Eigen::Vector3d stage_true_m() const noexcept;
  Eigen::Vector2d tip_over_sample_m() const noexcept;  // q_tip
  double tip_height_m() const noexcept;                // apex above the surface under it
  double tip_above_substrate_m() const noexcept;       // apex above the substrate plane
  double substrate_height_m(const Eigen::Vector2d& sample_m) const noexcept;
  const std::vector<RigParticle>& particles() const noexcept { return particles_; }
  // The particles where they are now, resting on the substrate (centre at
  // substrate height + radius), ids in order: what the OM camera and the
  // views draw.
  std::vector<core::ParticleState> particle_states() const;
  const RigContact& contact() const noexcept { return contact_; }
  const physics::ProbeSimulator& probe() const noexcept { return probe_; }
  const VirtualRigConfig& config() const noexcept { return config_; }
  // The sample point under the tip for a stage position (x, y).
  Eigen::Vector2d sample_under_tip(const Eigen::Vector2d& stage_xy_m) const noexcept;
  static Eigen::Vector2d sample_under_tip(const VirtualRigConfig& config, const Eigen::Vector2d& stage_xy_m) noexcept;
  // The push model the rig uses for a particle.
  const physics::PushModel& push_model(int particle) const;

  // The true surface of a square region of the sample (substrate plane and
  // the particles where they are now), for simulated AFM images (e.g. the
  // tapping-mode image of the tip calibration, Fig. 7.8).
  core::HeightMap true_surface(const Eigen::Vector2d& center_m, double size_m, int pixels) const;
  // The simulated AFM image of that region (physics/imaging/afm_imaging.hpp).
  core::HeightMap afm_image(const Eigen::Vector2d& center_m, double size_m, int pixels,
                               const physics::ScanOptions& options) const;

 private:
  double surface_under_tip_m(const Eigen::Vector2d& q_tip) const noexcept;
  void update_contact(double dt_s, const Eigen::Vector2d& stage_delta) noexcept;

  VirtualRigConfig config_;
  physics::ProbeSimulator probe_;
  physics::PiezoStage xy_stage_;
  std::vector<RigParticle> particles_;
  std::vector<std::unique_ptr<physics::PushModel>> models_;  // one per distinct radius
  std::vector<int> model_of_particle_;
  std::vector<double> contact_distance_m_;                   // horizontal centre distance at contact, per model
  physics::PushState push_state_;
  RigContact contact_;
  double last_pushed_m_ = 0, max_travel_m_ = 0;
  physics::DeflectionElectronicsParams electronics_;
  core::SeededRandom noise_;
  TaskRigReading reading_;
  double time_s_ = 0;
  double apex_m_ = 0;  // absolute height of the tip apex
  Eigen::Vector2d velocity_{0, 0};  // smoothed stage velocity
  Eigen::Vector2d anchor_particle_{0, 0}, anchor_tip_{0, 0};
  double anchor_pushed_ = 0;
};

}  // namespace telenano::tasks
