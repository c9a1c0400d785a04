// The tasks of the task-based teleoperation interface (thesis Sec. 7.5.2,
// Figs. 7.11-7.12) as controllers of a TaskRig (app/tasks/task_rig.hpp):
//   T1 ParkTask        the substrate moves up until the deflection reaches
//                      zeta_set, then back so that the tip stands h_set = R_a
//                      above it (Fig. 7.11);
//   T2 MoveTask        point-to-point motion of the stage;
//   T3 PushTask        the automatic push, Steps 4-11 with Eq. 7.16-7.18
//                      (app/tasks/push_task_geometry.hpp), contact detection at
//                      zeta_set and the stop on deflection saturation;
//   ContactLineScan    a contact-mode line at constant deflection, for the
//                      surface alignment calibration (Figs. 7.9-7.10).
// Each is a state machine: start(...), then once per loop tick
// `reference = tick(dt, reading)` until finished(). tick() allocates
// nothing and throws nothing (the ContactLineScan's profile is reserved at
// start()). Positions are stage references (x, y; z toward the sample).
//
// Deviations from the printed steps, each an option:
//  - T1 retracts by h_set plus the deflection held at contact, so the tip
//    ends h_set above the surface; the printed z = z_final - h_set leaves it
//    zeta_set lower (retract_adds_deflection = false gives the printed form);
//  - the particle contact of Step 8 has its own threshold: the tip-particle
//    deflection before the particle shears is a few nm (physics/pushing/push_static.hpp),
//    far below the substrate's zeta_set;
//  - Step 10 stops, by default, when the H_xy estimate (Eq. 7.13) says the
//    particle has moved dL on the sample (force-controlled pushing, Sec. 7.4)
//    rather than after the stage travel dL of Eq. 7.18 (control = open);
//  - Step 11 ("move from P to T") lifts the tip and returns the stage to the
//    frozen frame's position, where the particle is then seen at T;
//  - with a surface tilt calibrated, z follows the plane during every xy
//    move (the printed Step 7 re-parks with T1, which it still does).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <vector>

#include "app/tasks/push_task_geometry.hpp"
#include "app/tasks/surface_tilt.hpp"
#include "app/tasks/task_rig.hpp"
#include "physics/params/params.hpp"
#include "physics/pushing/push_model.hpp"
#include "physics/pushing/push_predictor.hpp"

namespace telenano::tasks {

enum class PushControl { hxy, open };

struct TaskSettings {
  // From the parameter set and the particle's pushing model: only
  // task_settings_for() sets them (NaN before: no second default here).
  static constexpr double kFromParams = std::numeric_limits<double>::quiet_NaN();
  double scale_m_per_V = kFromParams;         // S, for deflections from volts
  double noise_pp_V = kFromParams;            // the deflection's noise, peak to peak
  double saturation_V = kFromParams;          // stop (Sec. 7.5.4)
  double park_height_m = kFromParams;         // h_set = R_a
  double push_speed_m_per_s = kFromParams;    // V of Sec. 7.5.4
  double particle_threshold_V = kFromParams;  // Step 8: tip-particle contact
  double hxy_settle_m = kFromParams;          // y° - y(0) for H_xy (physics::settling_offset_m)
  // The tasks' own (Sec. 7.5.4).
  double surface_threshold_V = 1.3;      // T1 zeta_set (Sec. 7.5.4: -0.2 V free, -1.5 V set)
  double touch_threshold_V = 0;          // first touch (H_xy, predictor); 0: noise pp
  double approach_speed_m_per_s = 2e-6;  // Sec. 7.5.4: V ~ 2 um/s
  double retract_speed_m_per_s = 5e-6;
  double move_speed_m_per_s = 10e-6;
  bool retract_adds_deflection = true;
  double max_approach_m = 20e-6;         // T1 fails beyond this
  double settle_s = 0.03;                // after each move (25 ms stage settling)
  double baseline_s = 0.01;              // free deflection averaged before a detection
  PushControl control = PushControl::hxy;
  std::optional<tasks::SurfaceTilt> tilt;  // z follows the plane during xy moves
  bool repark_each_push = true;          // Step 7 every time
};

// Settings for a rig's parameter set and the pushing model of the particle
// radius: S, noise and saturation of the electronics, h_set = R_a, V, and
// from a short model push (0.6 um) the particle threshold of Step 8 (half
// the first deflection peak, at least twice the noise) and the H_xy settling
// offset (physics::settling_offset_m). InputError for a push speed of 0.
TaskSettings task_settings_for(const physics::Params& params, const physics::PushModel& model);

// A straight reference ramp at a speed, then a hold.
class Ramp {
 public:
  void start(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed_m_per_s) noexcept;
  Eigen::Vector3d advance(double dt_s) noexcept;  // the reference after dt
  bool arrived() const noexcept { return t_ >= duration_; }
  const Eigen::Vector3d& target() const noexcept { return to_; }
  Eigen::Vector3d now() const noexcept;

 private:
  Eigen::Vector3d from_ = Eigen::Vector3d::Zero(), to_ = Eigen::Vector3d::Zero();
  double duration_ = 0, t_ = 0;
};

// ------------------------------------------------------------------ T1
class ParkTask {
 public:
  void start(const Eigen::Vector3d& reference_now, const TaskSettings& settings) noexcept;
  Eigen::Vector3d tick(double dt_s, const TaskRigReading& reading) noexcept;
  bool finished() const noexcept { return phase_ == Phase::done || phase_ == Phase::failed; }
  bool failed() const noexcept { return phase_ == Phase::failed; }
  double contact_z_m() const noexcept { return contact_z_; }      // z_final
  double held_deflection_m() const noexcept { return held_zeta_; }
  double baseline_V() const noexcept { return v0_; }
  double parked_z_m() const noexcept { return parked_z_; }
  bool saturated() const noexcept { return saturated_; }

 private:
  enum class Phase { baseline, approach, hold, retract, settle, done, failed };
  TaskSettings s_;
  Phase phase_ = Phase::done;
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Ramp ramp_;
  double t_ = 0, v0_sum_ = 0, v0_ = 0, hold_sum_ = 0, travelled_ = 0;
  int n_ = 0;
  double contact_z_ = 0, held_zeta_ = 0, parked_z_ = 0;
  bool saturated_ = false;
};

// ------------------------------------------------------------------ T2
// Moves the stage by `delta` (x, y); z follows the calibrated tilt.
class MoveTask {
 public:
  void start(const Eigen::Vector3d& reference_now, const Eigen::Vector2d& delta_m, const TaskSettings& settings,
             double speed_m_per_s = 0) noexcept;
  Eigen::Vector3d tick(double dt_s, const TaskRigReading& reading) noexcept;
  bool finished() const noexcept { return done_; }

 private:
  TaskSettings s_;
  Ramp ramp_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  double settle_left_ = 0;
  bool done_ = true;
};

// z of the tip's parking height for a stage position, from the parked z at
// a reference stage position and the calibrated tilt.
double parked_z_at(const TaskSettings& s, double parked_z_m, const Eigen::Vector2d& parked_at_m,
                   const Eigen::Vector2d& stage_xy_m);

// ------------------------------------------------------------------ T3
struct PushTaskInput {
  // R_t (the parameter set's tip_radius_m) and R_a (the particle's): no defaults here.
  PushTaskInput(double tip_radius, double particle_radius) : tip_radius_m(tip_radius), particle_radius_m(particle_radius) {}
  double tip_radius_m, particle_radius_m;
  // World positions at the frozen frame (the OM frame's linear part applied
  // to the pixels, Eq. 7.14): tip M, particle O, target T.
  Eigen::Vector2d tip_M_m{0, 0}, particle_O_m{0, 0}, target_T_m{0, 0};
  Eigen::Vector2d frozen_stage_m{0, 0};  // stage xy when the image was frozen
  double parked_z_m = 0;                 // T1's parked z ...
  Eigen::Vector2d parked_at_m{0, 0};     // ... at this stage xy
};

struct PushTaskResult {
  bool contact_found = false;
  bool stopped_on_saturation = false;
  bool hxy_sheared = false;
  // H_xy control whose estimate never saw the shear: the push stopped at S
  // (Eq. 7.18), as in open control, instead of running on past it.
  bool stopped_at_end_point = false;
  tasks::PushTaskGeometry geometry;
  Eigen::Vector2d approach_stage_m{0, 0};  // the stage at P' (Step 5)
  Eigen::Vector2d contact_stage_m{0, 0};   // P (Step 8)
  Eigen::Vector2d touch_stage_m{0, 0};     // first touch (deflection above the noise)
  Eigen::Vector2d end_stage_m{0, 0};       // where the push stopped (S of Eq. 7.18 in open control)
  double push_travel_m = 0;                // stage travel from the first touch to the stop
  double estimated_displacement_m = 0;     // H_xy: the particle's travel on the sample
  double peak_deflection_V = 0;            // above the free baseline
  const char* failure = "";                // non-empty when failed
};

class PushTask {
 public:
  // `predictor` (optional, not owned) is started at the first touch and fed
  // the live data until the push stops.
  void start(const PushTaskInput& input, const TaskSettings& settings, const Eigen::Vector3d& reference_now,
             physics::PushPredictor* predictor = nullptr);
  Eigen::Vector3d tick(double dt_s, const TaskRigReading& reading) noexcept;
  bool finished() const noexcept { return phase_ == Phase::done || phase_ == Phase::failed; }
  bool failed() const noexcept { return phase_ == Phase::failed; }
  // The thesis' step number being executed (4-11; 12 when done).
  int step() const noexcept;
  const char* phase_name() const noexcept;
  const PushTaskResult& result() const noexcept { return result_; }
  bool pushing() const noexcept { return phase_ == Phase::seek || phase_ == Phase::push; }

 private:
  enum class Phase { lift, to_approach, lower, repark, baseline, seek, push, lift_end, back, settle, done, failed };
  void fail(const char* why) noexcept;
  double park_z(const Eigen::Vector2d& xy) const noexcept;
  void follow_live(double dt_s, const TaskRigReading& r) noexcept;

  PushTaskInput in_{TaskSettings::kFromParams, TaskSettings::kFromParams};  // start() sets it
  TaskSettings s_;
  physics::PushPredictor* predictor_ = nullptr;
  physics::HxyEstimator hxy_{0.0};
  Phase phase_ = Phase::done;
  Ramp ramp_;
  ParkTask park_;
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d park_xy_{0, 0};
  double park_z_ = 0, lift_m_ = 0;
  double t_ = 0, v0_sum_ = 0, v0_ = 0, time_since_touch_ = 0;
  int n_ = 0;
  bool touched_ = false;
  Eigen::Vector2d last_free_{0, 0};
  Eigen::Vector2d end_point_S_m_{0, 0};  // S of Eq. 7.18 (stage), set at contact
  PushTaskResult result_;
};

// ------------------------------------------------ contact-mode line
// From the reference now (tip parked above a particle-free spot): approach
// to zeta_set, scan `delta` (x, y stage travel) at constant deflection
// (integral feedback on z), retract by `retract_m`. The profile: the tip's
// travel over the sample (-stage travel) and the surface height there
// (-z plus the deflection error, up to a constant).
class ContactLineScan {
 public:
  void start(const Eigen::Vector3d& reference_now, const Eigen::Vector2d& delta_m, int points,
             const TaskSettings& settings, double speed_m_per_s = 1e-6, double retract_m = 1e-6);
  Eigen::Vector3d tick(double dt_s, const TaskRigReading& reading) noexcept;
  bool finished() const noexcept { return phase_ == Phase::done || phase_ == Phase::failed; }
  bool failed() const noexcept { return phase_ == Phase::failed; }
  const std::vector<double>& position_m() const { return s_m_; }   // along the line, over the sample
  const std::vector<double>& height_m() const { return z_m_; }
  const std::vector<Eigen::Vector2d>& stage_m() const { return xy_; }

 private:
  enum class Phase { park, scan, retract, done, failed };
  TaskSettings s_;
  Phase phase_ = Phase::done;
  ParkTask park_;
  Ramp ramp_;
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero(), start_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d delta_{0, 0};
  double speed_ = 1e-6, retract_ = 1e-6, z_ = 0, v_set_ = 0, next_s_ = 0, spacing_ = 0, t_ = 0;
  int points_ = 0;
  std::vector<double> s_m_, z_m_;
  std::vector<Eigen::Vector2d> xy_;
};

}  // namespace telenano::tasks
