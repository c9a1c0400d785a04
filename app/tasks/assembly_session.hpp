// The task-based pushing pipeline of thesis Sec. 7.5.2 on the virtual rig,
// from the optical microscope's view to the assembled pattern (Fig. 7.24):
//
//   1. coordinate frame (Eq. 7.14): a particle tracked through a 5 x 5 scan
//      of the stage in 1 um steps (Fig. 7.7), fitted by least squares;
//   2. surface tilt: two contact-mode lines, along x and y, in a particle-
//      free margin (Figs. 7.9-7.10);
//   3. tip position (Eq. 7.15): a particle brought near the cantilever's end
//      (T2), located in the OM image and in a tapping-mode AFM image;
//   4. T1: park the tip R_a above the substrate;
//   5. the operator's clicks on the frozen image: each particle (detected
//      by the chosen method) and each target; the planner
//      (app/tasks/assembly_planner.hpp) orders the pushes;
//   6. T3 for every leg, with the predictive display (physics/pushing/push_predictor.hpp)
//      animated live and compared afterwards with the post-push image.
//
// The simulated operator clicks on each particle at a random point within
// `click_spread` radii of its centre. All randomness is seeded.
// Positions the tasks use are world positions at the frozen frame: the
// calibrated frame's linear part applied to (pixel - tip pixel), i.e. the
// lab position relative to the tip (app/vision/om_frame.hpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/tasks/assembly_planner.hpp"
#include "app/tasks/rig_daq_world.hpp"
#include "app/tasks/slave_task_rig.hpp"
#include "app/tasks/push_tasks.hpp"
#include "app/tasks/surface_tilt.hpp"
#include "app/tasks/task_rig.hpp"
#include "app/tasks/task_world.hpp"
#include "app/vision/detect.hpp"
#include "app/vision/om_camera.hpp"
#include "app/vision/om_frame.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/json.hpp"
#include "physics/imaging/virtual_sample.hpp"
#include "physics/params/params.hpp"
#include "physics/pushing/push_predictor.hpp"

namespace telenano::tasks {

// The task loop's tick (1 kHz, as the haptics loop) and the most ticks one
// T3 leg may take (50 simulated minutes: a leg that has not ended by then
// never will).
inline constexpr double kTaskTick_s = 1e-3;
inline constexpr long kLegTickLimit = 3000000;

struct AssemblySetup {
  physics::Params params;            // the nominal set: the tasks' and the predictive display's
  std::optional<physics::Params> rig_params;  // the rig's true set, when it differs from the nominal one
  physics::VirtualSample sample;     // particles and substrate (its surface map is not used)
  std::vector<Eigen::Vector2d> targets_m;  // sample frame
  vision::OmCamera camera = vision::thesis_camera(); // the true camera
  // Sample point under the tip at the start (stage at its centre); default:
  // 3 um above the middle of the sample's top edge, a particle-free margin.
  std::optional<Eigen::Vector2d> tip_over_sample_m;
  vision::DetectMethod method = vision::DetectMethod::components;
  tasks::PushControl control = tasks::PushControl::hxy;
  double click_spread = 0.5;         // simulated clicks within this many radii of the centre
  bool calibrate = true;             // false: the true frame, tilt and tip (isolates the push errors)
  // The operator's first guess of the tip pixel (from the cantilever's
  // outline) before the tip calibration: the true one plus this offset.
  Eigen::Vector2d tip_guess_offset_px{12, -8};
  std::uint64_t seed = 1;
  std::string images_dir;            // "" no pictures
  int predictive_frames = 3;         // pictures of the predictive display per push (images_dir)
  // The rig the tasks drive. None: the virtual rig in process (the tasks
  // step it directly). A rig file (kind comedi, device sim): the thesis DAQ
  // rig slave (haptics/slaves/daq_rig_slave.hpp) with that file's channels,
  // constants and safety, on the simulated board whose analog world is the
  // virtual rig (rig_daq_world.hpp); the OM frames are that world's, as the
  // rig moved its particles.
  std::optional<haptics::RigConfig> daq_rig;
  // Across the link (assemble --slave net://, docs/network.md): the slave
  // the tasks drive and the world at its end that shows the frames, the
  // scans and the truth (not owned; both or neither). The virtual rig is
  // then the slave's, built there from rig_config_of(this setup).
  haptics::SlaveDevice* remote_slave = nullptr;
  TaskWorld* remote_world = nullptr;
  // T1's contact (plus the tilt's fall across the field) in the slave's z,
  // for the slave's end to set its soft limit past (its own margin).
  std::function<void(double contact_z_m)> remote_soft_limit;
};

// The virtual rig a setup describes (its true set, particles, substrate,
// start, seed, the camera's beam).
tasks::VirtualRigConfig rig_config_of(const AssemblySetup& setup);

// What the views draw while the pipeline runs (copied out to a UI thread).
struct SessionProgress {
  double time_s = 0;
  std::string activity;                        // e.g. "T3 particle 2: step 8, find contact"
  Eigen::Vector2d tip_over_sample_m{0, 0};
  double tip_height_m = 0;
  double deflection_V = 0;
  std::vector<tasks::RigParticle> particles; // true (sample frame)
  int pushing = -1;                            // particle being pushed
  bool predicted = false;
  Eigen::Vector2d predicted_model_m{0, 0}, predicted_hxy_m{0, 0};  // sample frame
  std::vector<Eigen::Vector2d> targets_m;
};
// Called every `progress_interval_s` of simulated time; return false to abort.
using ProgressCallback = std::function<bool(const SessionProgress&)>;

struct LegResult {
  int particle = -1, target = -1, leg = 0;
  Eigen::Vector2d from_world_m{0, 0}, to_world_m{0, 0};
  tasks::PushTaskResult task;
  bool failed = false;
  Eigen::Vector2d predicted_model_m{0, 0}, predicted_hxy_m{0, 0};  // sample frame, at the end
  Eigen::Vector2d detected_m{0, 0};   // post-push image, mapped to the sample frame
  bool detected = false;
  Eigen::Vector2d true_m{0, 0};
  double simulated_s = 0;
};

struct AssemblyResult {
  json::Value report;          // everything below, as JSON (the CLI's result.json)
  bool aborted = false;        // the callback asked to stop, or the slave faulted: the report holds what was done
  bool slave_fault = false;    // the rig slave latched a fault (and retreated): report["slave"] says which
  bool feasible = false;
  std::vector<LegResult> legs;
  std::vector<double> final_error_m;  // per target
  double max_error_m = 0, rms_error_m = 0;
};

class AssemblySession {
 public:
  explicit AssemblySession(const AssemblySetup& setup);
  ~AssemblySession();

  // The whole pipeline (1.-6.). Throws InputError for a setup it cannot run.
  // When the callback returns false the pipeline stops at its next tick and
  // returns with `aborted` set.
  AssemblyResult run(const ProgressCallback& on_progress = nullptr, double progress_interval_s = 0.05);

  // Pieces, for the desktop app and the tests.
  core::Image frame(const std::optional<vision::Roi>& roi = std::nullopt);  // what the camera sees now
  // The virtual rig in this process (not across the link: remote() is false).
  const tasks::VirtualTaskRig& rig() const { return *rig_; }
  bool remote() const { return !rig_; }
  // The world the pipeline sees (this process's rig, or the slave's end's).
  tasks::TaskWorld& world() { return *world_; }
  // What the tasks drive: the virtual rig itself, or the rig slave over it.
  const tasks::TaskRig& stage() const { return *stage_; }
  // The rig slave when there is one (setup.daq_rig or setup.remote_slave),
  // else null; after a fault it latched, run() has let its retreat finish.
  haptics::SlaveDevice* slave() { return slave_rig_ ? &slave_rig_->slave() : nullptr; }
  bool slave_faulted() const { return slave_fault_; }
  const AssemblySetup& setup() const { return setup_; }
  const vision::OmFrame& frame_calibration() const { return frame_; }
  Eigen::Vector2d tip_pixel() const { return tip_px_; }
  // World position (frozen frame) of a pixel, and back.
  Eigen::Vector2d world_of_pixel(const Eigen::Vector2d& px) const;
  Eigen::Vector2d pixel_of_world(const Eigen::Vector2d& w) const;
  // Sample frame of a world position at the frozen frame (simulation only).
  Eigen::Vector2d sample_of_world(const Eigen::Vector2d& w) const;

  json::Value calibrate_frame();
  json::Value calibrate_tilt();
  json::Value calibrate_tip();
  json::Value park();

  // One T3 leg, stepped by its caller: run() drives every leg of its plan
  // with these, and so does the desktop app's workbench (paced to a multiple
  // of real time and published live, app/tasks/push_workbench.hpp).
  //   start_leg(): a click on the particle in `image` where the leg starts
  //     (detected by `detect`, expecting `particle_radius_m`), then T3 from
  //     there to the leg's end with the predictive display
  //     (physics/pushing/push_predictor.hpp) of that radius;
  //   step_leg(): one tick of kTaskTick_s; false once the leg is over
  //     (finished, aborted, or kLegTickLimit ticks gone);
  //   leg(): the running task, its predictor and settings, the ticks so far.
  struct RunningLeg {
    explicit RunningLeg(const tasks::TaskSettings& s) : settings(s) {}
    tasks::PushTask task;
    std::unique_ptr<physics::PushPredictor> predictor;
    tasks::TaskSettings settings;
    Eigen::Vector2d from_world_m{0, 0};  // where the click found the particle (the plan's point when it did not)
    long ticks = 0;
    double start_s = 0;                  // the rig's time at the start
    bool over() const { return task.finished() || ticks >= kLegTickLimit; }
  };
  void start_leg(const tasks::PushLeg& leg, double particle_radius_m, const core::Image& image,
                 vision::DetectMethod detect);
  bool step_leg();
  const RunningLeg& leg() const { return *leg_; }

  // Stops what runs (a calibration, T1, a leg, the pipeline) at its next
  // tick: they return early and start nothing more. (Also what a callback
  // returning false does.)
  void abort() { aborted_ = true; }
  bool aborted() const { return aborted_; }

  Eigen::Vector2d frozen_stage_m() const { return frozen_stage_; }
  // The stage's reference now (x, y, z).
  const Eigen::Vector3d& reference() const { return ref_; }
  bool parked() const { return parked_; }
  // Progress reports during the calibrations and T1 (run() sets its own).
  void set_progress_callback(ProgressCallback cb, double interval_s = 0.05) {
    on_progress_ = std::move(cb);
    progress_interval_s_ = interval_s;
  }

 private:
  struct Impl;
  // Ticks `task` until it finishes (or the session aborts, or `limit` ticks).
  template <class Task>
  void run_task(Task& task, const char* activity, long limit = 2000000);
  void move_stage_to(const Eigen::Vector2d& xy, const char* activity);
  void publish(const char* activity, int pushing, const physics::PushPredictor* predictor, bool force = false);
  Eigen::Vector2d simulated_click(const Eigen::Vector2d& sample_m, double radius_m);
  // One tick of the tasks' rig toward ref_; a slave's latched fault stops the session.
  void tick_rig();
  // After a slave's fault: let its retreat run to the end (bounded).
  void finish_retreat();
  AssemblyResult run_pipeline(const ProgressCallback& on_progress, double progress_interval_s);

  AssemblySetup setup_;
  tasks::VirtualRigConfig rig_config_;
  std::unique_ptr<tasks::VirtualTaskRig> rig_;  // null across the link
  std::unique_ptr<tasks::LocalTaskWorld> local_world_;
  tasks::TaskWorld* world_ = nullptr;           // local_world_ or setup.remote_world
  // With setup.daq_rig: the board's analog world (rig_), the board, the slave.
  tasks::RigDaqStack daq_;
  std::unique_ptr<tasks::SlaveTaskRig> slave_rig_;
  tasks::TaskRig* stage_ = nullptr;  // rig_ or slave_rig_
  bool slave_fault_ = false;
  tasks::TaskSettings settings_;
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d frozen_stage_{0, 0};
  vision::OmFrame frame_;       // calibrated (or true)
  Eigen::Vector2d tip_px_{0, 0}; // calibrated (or true)
  double parked_z_ = 0;
  Eigen::Vector2d parked_at_{0, 0};
  bool parked_ = false;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<RunningLeg> leg_;
  ProgressCallback on_progress_;
  double progress_interval_s_ = 0.05, last_progress_s_ = -1;
  bool aborted_ = false;
};

// Targets from a JSON file (sample frame, metres):
//   {"targets_m": [[x, y], ...]}                           explicit points
//   {"line_m": [[x0, y0], [x1, y1]], "count": N}           N points on a line (Fig. 7.24)
//   {"polyline_m": [[x, y], ...], "count": N}              N points along a drawn pattern
// FileError / InputError naming the key when malformed.
std::vector<Eigen::Vector2d> read_targets(const std::string& path);
std::vector<Eigen::Vector2d> targets_from_json(const json::Value& doc, const std::string& origin);

}  // namespace telenano::tasks
