// The slave of the 3-DOF master (issue 17; thesis Ch. 8's future work): the
// Nano Simulator's pushing model with the tip moved in x, y and z.
//
//  - z (toward the sample, the 1-DOF slave's axis): physics::ProbeSimulator,
//    the z stage, the quasi-static cantilever against the tip-sample law of
//    the set (MD contact), as the 1-DOF Nano Simulator slave;
//  - x, y: the tip over the sample follows its command (an ideal lateral
//    stage: the lateral piezo's PI loop and LVDT noise are left out, as the
//    touch-mica scenario leaves out the z stage's, docs/haptics.md);
//  - the particle: once the tip, below the particle's top, comes within the
//    pushing model's contact distance of its centre while moving toward it,
//    a push starts along the line of centres d (phi = push_direction_rad of
//    d to the cantilever) and physics::step_push (Eq. 7.11) runs with the
//    tip's travel along d as the stage travel; the particle moves on the
//    sample along d by the model's pushed distance. The push ends when the
//    tip rises above the particle, backs off by 20 nm or passes beside it.
//
// Sensed forces (what the controller gets), each the force the tip applies
// to its environment along +axis (z: the normal force pressing the sample,
// the 1-DOF slave's F_s = k_c S V):
//  - normal channel: the deflection zeta_z (substrate contact + the push's)
//    through the deflection electronics (Eq. 3.2: noise, +-10 V saturation)
//    read back with S: F_z = k_c zeta_z;
//  - torsional channel: the lateral deflection zeta_lateral (the push's,
//    e_X . u) through the same electronics, with the optical lever's
//    lateral sensitivity S_lateral = S 3 L_z / (2 L_y): the normal signal
//    follows the beam's end slope 3 zeta / (2 L_y), the lateral one the
//    twist u_X / L_z of a tip L_z high (an assumption: Table 3.1 gives no
//    lateral calibration; 15x finer than S for Sec. 7.5.4's cantilever);
//  - the in-plane force from the tip deflection u = zeta_lateral e_X +
//    zeta_y e_b + zeta_z,push e_n through the cantilever's stiffness
//    (F = K u, K = C^-1 of Eq. 3.3 in the push frame), its (e_s, e_l) part
//    mapped onto the sample's x, y (e_s = -d, e_l = e_z x e_s). zeta_y
//    (along the beam) is the model's: a quadrant detector measures the
//    bending and the torsion only (stated in docs/haptics.md).
// Noise-free this is exactly the model's force on the tip in the plane.
// advance() allocates nothing and throws nothing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "physics/core/seeded_random.hpp"
#include "physics/params/params.hpp"
#include "physics/probe/probe_simulator.hpp"
#include "physics/pushing/push_simulator.hpp"

namespace telenano::haptics {

struct Push3dSlaveConfig {
  physics::Params params;
  // Real time: every push in its (s, z) plane, the lateral direction
  // condensed (physics/pushing/push_model.hpp), as the virtual task rig.
  physics::PushOptions push_options{.condense_lateral = true};
  // The particle's centre on the sample: at this bearing from the tip's
  // start (counter-clockwise from +x) and this far beyond the contact distance.
  double particle_bearing_deg = 45;
  double particle_clearance_m = 300e-9;
  double start_height_m = 50e-9;          // tip apex above the substrate at the start
  double cantilever_angle_deg = 0;        // the beam from the tip toward its base: 0 toward -y, 90 toward +x
  std::uint64_t seed = 1;
};

struct Push3dReading {
  std::array<double, 3> position_m{};  // x, y: tip over the sample from its start; z: z stage (LVDT) from its start
  std::array<double, 3> force_N{};     // the tip on its environment along +x, +y, +z (sensed)
  double normal_V = 0, lateral_V = 0;  // the two deflection channels' outputs
  bool saturated = false;              // either channel at +-saturation
};

struct Push3dTruth {
  Eigen::Vector2d tip_m{0, 0};         // tip over the sample, from its start
  double tip_height_m = 0;             // apex above the substrate
  Eigen::Vector2d particle_m{0, 0};    // particle centre on the sample
  bool substrate_contact = false;      // tip on the substrate (ProbeSimulator's contact)
  bool particle_contact = false;       // a push is running
  int pushes = 0;                      // pushes started so far
  Eigen::Vector2d direction{1, 0};     // d of the current (or last) push
  double push_direction_rad = 0;       // its phi
  physics::PushSample push;            // the pushing model's view (the last push)
  Eigen::Vector3d force_N{0, 0, 0};    // the tip on its environment (model truth, sample x, y, z toward the sample)
  double zeta_lateral_m = 0;           // the torsional deflection (model)
};

class Push3dSlave {
 public:
  // telenano::InputError for a set the models refuse.
  explicit Push3dSlave(const Push3dSlaveConfig& config);

  // The tip's reference: x, y over the sample and z toward the sample, each
  // from the start.
  void command(const std::array<double, 3>& reference_m) noexcept;
  void advance(double dt_s) noexcept;
  const Push3dReading& read() const noexcept { return reading_; }
  const Push3dTruth& truth() const noexcept { return truth_; }

  const physics::PushModel& model() const noexcept { return model_; }
  const Push3dSlaveConfig& config() const noexcept { return config_; }
  // Tip apex to particle centre in the plane at first touch (the model's).
  double contact_distance_m() const noexcept { return contact_distance_m_; }
  double k_c_N_per_m() const noexcept { return config_.params.cantilever.stiffness_N_per_m; }
  double lateral_sensitivity_m_per_V() const noexcept;  // S_lateral
  // Across the beam (1 / C_XX): the stiffness the torsional channel reads.
  double lateral_stiffness_N_per_m() const noexcept;

 private:
  void update_push(double dt_s) noexcept;
  void sense() noexcept;

  Push3dSlaveConfig config_;
  physics::PushModel model_;
  physics::ProbeSimulator probe_;
  physics::DeflectionElectronicsParams electronics_;
  core::SeededRandom noise_;
  physics::PushState push_state_;
  Eigen::Matrix3d push_stiffness_;  // K = C^-1 of the current push's frame (uncondensed)
  double contact_distance_m_ = 0;
  std::array<double, 3> reference_m_{};
  double time_s_ = 0;
  double z0_measured_m_ = 0;
  Eigen::Vector2d particle_start_m_{0, 0}, contact_tip_m_{0, 0};
  double max_travel_m_ = 0;
  Push3dTruth truth_;
  Push3dReading reading_;
};

}  // namespace telenano::haptics
