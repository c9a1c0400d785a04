// The pushing mode's engine (the desktop app's "Pushing" mode, issue 7): the
// task-based pipeline of app/tasks/assembly_session.hpp driven by an operator's
// clicks instead of a targets file, with the long work on a worker thread so
// the UI keeps drawing.
//
//   calibrate()  on the worker: the OM frame (Eq. 7.14), the surface tilt,
//                the tip position (Eq. 7.15) and T1; then the frozen image;
//   detect()     on the caller's thread, while idle: the particle under a
//                click on the frozen image, by the chosen detector;
//   plan()       the planner (app/tasks/assembly_planner.hpp) over the clicked
//                particles and targets (pixels of the frozen image);
//   run()        on the worker: T3 for every leg of a plan, stepped at a
//                chosen multiple of real time, with the predictive display
//                (physics/pushing/push_predictor.hpp) published live and compared
//                after each leg with the post-push image.
//
// Threads: the worker owns the session while a job runs; the caller reads
// what it publishes through live() (a copy taken under the lock, STYLE.md)
// and calls nothing else on the session until busy() is false.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/tasks/assembly_session.hpp"

namespace telenano::tasks {

// One leg's outcome: the prediction against the post-push image.
struct PushLegReport {
  int move = 0, leg = 0, legs = 1;   // move in plan order; leg of its legs
  int pick = -1;                     // the operator's particle (index into the picks)
  bool failed = false;
  std::string why;                   // when failed
  Eigen::Vector2d goal_px{0, 0};     // where this leg should leave it (frozen image)
  Eigen::Vector2d predicted_px{0, 0}, detected_px{0, 0};
  Eigen::Vector2d predicted_m{0, 0}, detected_m{0, 0};  // sample frame
  bool detected = false;
  double predicted_vs_detected_m = 0;   // the predictive display's miss
  double error_m = 0;                   // detected centre to the leg's goal (the image's word)
  double true_error_m = -1;             // the simulation's truth to the goal (virtual rig only)
  double simulated_s = 0, wall_s = 0;
};

// The workbench's jobs; push_job_name: "calibration", "push", "" (none).
enum class PushJob { none, calibration, push };
const char* push_job_name(PushJob job);

// What the views draw (copied out to the UI thread).
struct PushLive {
  bool busy = false;
  PushJob job = PushJob::none;
  std::string activity;              // e.g. "T3: step 10, push"
  std::string error;                 // the last job's failure ("" none)
  std::uint64_t frame_serial = 0;    // changes with each new frame (frame_if_new)
  // The sample moved under the camera since the frozen image by this many
  // pixels (the stage is away from the frozen position during a push).
  Eigen::Vector2d shift_px{0, 0};
  Eigen::Vector2d tip_over_sample_m{0, 0};
  double tip_height_m = 0, deflection_V = 0, sim_time_s = 0;
  double real_time_factor = 0;       // simulated s per wall s over the last job stretch
  std::vector<tasks::RigParticle> truth;  // the rig's particles (sample frame)
  // The leg running now: the pick, the predictive display (sample frame and
  // frozen-image pixels), and the deflection trace measured vs model.
  int pushing_pick = -1, move = -1, leg = -1, legs_total = 0;
  // predicted_m (the 3-D and 2-D views) at 30 Hz; the OM marks with each
  // frame (the image and its marks of one instant).
  bool model_started = false, predicted = false;
  Eigen::Vector2d predicted_m{0, 0}, predicted_px{0, 0}, hxy_px{0, 0};
  double predicted_pushed_m = 0;
  double frame_cost_s = 0;           // the last live frame's render time
  // The model in the camera now (30 Hz): the frozen-image pixel and the
  // sample's shift now; the OM panel's disc moves with these between frames.
  Eigen::Vector2d predicted_now_px{0, 0}, shift_now_px{0, 0};
  std::vector<double> trace_t_s, trace_measured_V, trace_model_V;
  std::vector<PushLegReport> legs;   // done so far in this run
  bool calibrated = false;
  json::Value calibration;           // {"frame", "tilt", "tip", "park"} as the session reports them
};

// A pick: a particle the operator clicked, its detected centre, a target.
struct PushPick {
  Eigen::Vector2d center_px{0, 0};
  double radius_px = 0;
  std::optional<Eigen::Vector2d> target_px;  // none: an obstacle the planner avoids
  bool placed = false;                       // pushed to its target in an earlier run
};

struct PushPlanView {
  tasks::AssemblyPlan plan;              // world coordinates of the frozen frame
  std::vector<int> pick_of_particle;       // planner particle -> pick
  std::vector<Eigen::Vector2d> targets_px;
};

// The pushing mode's virtual rig: the thesis' Sec. 7.5.4 parameters, a
// 30 um sample with five particles of R_a on a slightly tilted substrate,
// the thesis camera (Eq. 7.14).
AssemblySetup pushing_mode_setup(std::uint64_t seed = 3);

class PushWorkbench {
 public:
  explicit PushWorkbench(const AssemblySetup& setup);
  ~PushWorkbench();  // aborts a running job and joins
  PushWorkbench(const PushWorkbench&) = delete;
  PushWorkbench& operator=(const PushWorkbench&) = delete;

  // Simulated seconds per wall second for the pushes (<= 0: as fast as it
  // goes), up to kMaxSpeed.
  static constexpr double kMaxSpeed = 1000;
  void set_speed(double factor) { speed_.store(factor); }
  double speed() const { return speed_.load(); }

  bool busy() const { return busy_.load(); }
  PushLive live() const;
  // Latest frame only when it changed since `serial` (cheap per UI frame).
  bool frame_if_new(std::uint64_t serial, core::Image& out, std::uint64_t& new_serial) const;

  // Jobs; false (and nothing starts) while one runs.
  bool calibrate();
  bool run(const PushPlanView& plan, const std::vector<PushPick>& picks, vision::DetectMethod method);
  // Stops the running job at its next tick (a flag the worker polls; the
  // session stops through its own abort state, not an exception).
  void abort() {
    if (busy_.load()) abort_.store(true);
  }
  // After abort the session is spent: the owner makes a new workbench.
  bool spent() const { return spent_.load(); }

  // Idle only (nullopt/empty while busy or before the calibration).
  std::optional<vision::Detection> detect(const Eigen::Vector2d& click_px, vision::DetectMethod method) const;
  // Every particle on the frozen image (app/vision/detect.hpp detect_all,
  // the expected radius R_a); idle and calibrated only, else empty.
  std::vector<vision::Detection> detect_all(vision::DetectMethod method) const;
  // Plan the picks with targets; the picks without and `obstacles_px`
  // (frozen-image pixels, e.g. the particles detected but not picked) are
  // obstacles the pushes keep clear of; `why` on failure.
  std::optional<PushPlanView> plan(const std::vector<PushPick>& picks, std::string& why,
                                   const std::vector<Eigen::Vector2d>& obstacles_px = {}) const;
  // Frozen-image pixel <-> sample frame (the views' 3-D and 2-D frame).
  std::optional<Eigen::Vector2d> sample_of_pixel(const Eigen::Vector2d& px) const;
  Eigen::Vector2d pixel_of_world(const Eigen::Vector2d& w) const { return session_->pixel_of_world(w); }
  double scale_m_per_px() const;
  Eigen::Vector2d tip_pixel() const { return session_->tip_pixel(); }
  const AssemblySetup& setup() const { return setup_; }
  const core::Image& frozen() const { return frozen_; }  // idle only

 private:
  void start_job(PushJob job, std::function<void()> work);
  void publish_frame(core::Image frame, const Eigen::Vector2d& shift_px);
  vision::OmCamera live_camera() const;
  // The live view's camera thread: the worker posts the rig's state (and
  // the marks of that instant) without waiting; the camera renders the
  // newest post and publishes the frame with its marks.
  struct CameraPost {
    Eigen::Vector2d tip_over_sample_m{0, 0}, shift_px{0, 0};
    std::vector<core::ParticleState> particles;
    bool predicted = false;
    Eigen::Vector2d predicted_px{0, 0}, hxy_px{0, 0};
    double predicted_pushed_m = 0;
  };
  void post_frame(CameraPost post);
  void flush_camera();  // drop a pending post, wait for the one rendering
  void camera_loop();
  void calibrate_job();
  void run_job(PushPlanView plan, std::vector<PushPick> picks, vision::DetectMethod method);

  AssemblySetup setup_;
  std::unique_ptr<AssemblySession> session_;
  core::Image frozen_;
  mutable std::mutex mutex_;
  PushLive live_;
  core::Image live_frame_;  // the OM camera now (RGB), frame_serial in live_
  std::thread worker_, camera_;
  std::condition_variable camera_cv_;
  std::optional<CameraPost> camera_post_;  // under mutex_
  bool camera_rendering_ = false, camera_stop_ = false;
  std::uint64_t camera_seed_ = 0;
  std::atomic<bool> busy_{false}, abort_{false}, spent_{false}, calibrated_{false};
  std::atomic<double> speed_{5.0};
};

}  // namespace telenano::tasks
