#include "app/tasks/push_workbench.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"
#include "physics/pushing/push_predictor.hpp"

namespace telenano::tasks {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kPublishWall_s = 1.0 / 30;  // live data to the UI

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

AssemblySetup pushing_mode_setup(std::uint64_t seed) {
  AssemblySetup setup;
  setup.params = physics::load_params(edge::preset_path("thesis-7.5.4"));
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 30e-6;
  spec.xres = spec.yres = 64;  // the map is not used (the rig's particles are spheres)
  spec.count = 5;
  spec.radii_m = {setup.params.particle.radius_m};
  spec.seed = seed;
  spec.tilt_x_deg = 0.3, spec.tilt_y_deg = -0.2;
  setup.sample = physics::make_sample(spec);
  setup.seed = 1;
  return setup;
}

vision::OmCamera PushWorkbench::live_camera() const {
  // The live view without supersampling (the frames the detector reads keep it).
  vision::OmCamera c = setup_.camera;
  c.supersampling = 1;
  return c;
}

PushWorkbench::PushWorkbench(const AssemblySetup& setup) : setup_(setup) {
  session_ = std::make_unique<AssemblySession>(setup_);
  frozen_ = vision::render_om_frame(setup_.camera, session_->rig().tip_over_sample_m(), session_->rig().particle_states(),
                            std::nullopt, setup_.seed * 7919 + 1);
  live_frame_ = frozen_;
  live_.frame_serial = 1;
  live_.tip_over_sample_m = session_->rig().tip_over_sample_m();
  live_.truth = session_->rig().particles();
  camera_seed_ = setup_.seed * 7919 + 100;
  camera_ = std::thread([this] { camera_loop(); });
}

PushWorkbench::~PushWorkbench() {
  abort_.store(true);
  if (worker_.joinable()) worker_.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    camera_stop_ = true;
  }
  camera_cv_.notify_all();
  camera_.join();
}

void PushWorkbench::post_frame(CameraPost post) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    camera_post_ = std::move(post);  // a post not yet taken is replaced: the newest wins
  }
  camera_cv_.notify_all();
}

void PushWorkbench::flush_camera() {
  std::unique_lock<std::mutex> lock(mutex_);
  camera_post_.reset();
  camera_cv_.wait(lock, [this] { return !camera_rendering_; });
}

void PushWorkbench::camera_loop() {
  const vision::OmCamera cam = live_camera();
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    camera_cv_.wait(lock, [this] { return camera_stop_ || camera_post_.has_value(); });
    if (camera_stop_) return;
    CameraPost post = std::move(*camera_post_);
    camera_post_.reset();
    camera_rendering_ = true;
    const std::uint64_t seed = camera_seed_++;
    lock.unlock();
    const auto t0 = Clock::now();
    core::Image img = vision::render_om_frame(cam, post.tip_over_sample_m, post.particles, std::nullopt, seed);
    lock.lock();
    // The frame and the OM overlay's marks of the same instant.
    live_frame_ = std::move(img);
    ++live_.frame_serial;
    live_.shift_px = post.shift_px;
    live_.predicted = post.predicted;
    if (post.predicted) {
      live_.predicted_px = post.predicted_px;
      live_.hxy_px = post.hxy_px;
      live_.predicted_pushed_m = post.predicted_pushed_m;
    }
    live_.frame_cost_s = seconds_since(t0);
    camera_rendering_ = false;
    camera_cv_.notify_all();
  }
}

PushLive PushWorkbench::live() const {
  std::lock_guard<std::mutex> lock(mutex_);
  PushLive copy = live_;
  copy.busy = busy_.load();
  return copy;
}

bool PushWorkbench::frame_if_new(std::uint64_t serial, core::Image& out, std::uint64_t& new_serial) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_.frame_serial == serial) return false;
  out = live_frame_;
  new_serial = live_.frame_serial;
  return true;
}

void PushWorkbench::publish_frame(core::Image frame, const Vector2d& shift_px) {
  std::lock_guard<std::mutex> lock(mutex_);
  live_frame_ = std::move(frame);
  live_.shift_px = shift_px;
  ++live_.frame_serial;
}

const char* push_job_name(PushJob job) {
  switch (job) {
    case PushJob::calibration: return "calibration";
    case PushJob::push: return "push";
    case PushJob::none: break;
  }
  return "";
}

void PushWorkbench::start_job(PushJob job, std::function<void()> work) {
  if (worker_.joinable()) worker_.join();
  busy_.store(true);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_.job = job;
    live_.error.clear();
  }
  worker_ = std::thread([this, work = std::move(work)] {
    std::string error;
    try {
      work();
    } catch (const std::exception& e) {
      error = e.what();
    }
    flush_camera();  // no frame of this job after its end
    if (abort_.load()) spent_.store(true), error = "aborted: start again to use the rig";
    {
      std::lock_guard<std::mutex> lock(mutex_);
      live_.error = error;
      live_.job = PushJob::none;
      live_.activity = error.empty() ? "idle" : "stopped";
      live_.pushing_pick = -1;
      live_.predicted = live_.model_started = false;
    }
    busy_.store(false);
  });
}

bool PushWorkbench::calibrate() {
  if (busy_.load() || spent_.load()) return false;
  start_job(PushJob::calibration, [this] { calibrate_job(); });
  return true;
}

bool PushWorkbench::run(const PushPlanView& plan, const std::vector<PushPick>& picks, vision::DetectMethod method) {
  if (busy_.load() || spent_.load() || !calibrated_.load() || !plan.plan.feasible) return false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_.legs.clear();
    live_.trace_t_s.clear(), live_.trace_measured_V.clear(), live_.trace_model_V.clear();
  }
  start_job(PushJob::push, [this, plan, picks, method] { run_job(plan, picks, method); });
  return true;
}

// ------------------------------------------------ calibrations and T1
void PushWorkbench::calibrate_job() {
  auto wall_frame = Clock::now();
  const auto t0 = Clock::now();
  // The session publishes its tasks' state; the OM view follows at 15 Hz.
  session_->set_progress_callback(
      [&](const SessionProgress& s) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          live_.activity = s.activity;
          live_.tip_over_sample_m = s.tip_over_sample_m;
          live_.tip_height_m = s.tip_height_m;
          live_.deflection_V = s.deflection_V;
          live_.sim_time_s = s.time_s;
          live_.truth = s.particles;
          live_.real_time_factor = s.time_s / std::max(seconds_since(t0), 1e-6);
        }
        if (Clock::now() >= wall_frame) {
          CameraPost post;
          post.tip_over_sample_m = s.tip_over_sample_m;
          post.particles = session_->rig().particle_states();
          post_frame(std::move(post));
          wall_frame = Clock::now() + std::chrono::milliseconds(66);
        }
        return !abort_.load();
      },
      0.02);
  json::Value cal;
  cal["frame"] = session_->calibrate_frame();
  if (!session_->aborted()) cal["tilt"] = session_->calibrate_tilt();
  if (!session_->aborted()) cal["tip"] = session_->calibrate_tip();
  if (!session_->aborted()) cal["park"] = session_->park();
  session_->set_progress_callback(nullptr);
  if (session_->aborted()) return;  // stopped by abort(): the rig is spent
  flush_camera();
  frozen_ = vision::render_om_frame(setup_.camera, session_->rig().tip_over_sample_m(), session_->rig().particle_states(),
                            std::nullopt, setup_.seed * 7919 + 2);
  publish_frame(frozen_, Vector2d::Zero());
  std::lock_guard<std::mutex> lock(mutex_);
  live_.calibration = cal;
  live_.calibrated = true;
  live_.truth = session_->rig().particles();
  live_.tip_over_sample_m = session_->rig().tip_over_sample_m();
  live_.tip_height_m = session_->rig().tip_above_substrate_m();
  calibrated_.store(true);
}

// ------------------------------------------------ picking and planning
std::optional<vision::Detection> PushWorkbench::detect(const Vector2d& click_px, vision::DetectMethod method) const {
  if (busy_.load()) return std::nullopt;
  vision::DetectOptions o;
  o.method = method;
  o.expected_radius_px = setup_.params.particle.radius_m / scale_m_per_px();
  return vision::detect_particle(frozen_, click_px, o);
}

double PushWorkbench::scale_m_per_px() const { return session_->frame_calibration().scale_m_per_px; }

std::optional<Vector2d> PushWorkbench::sample_of_pixel(const Vector2d& px) const {
  if (busy_.load()) return std::nullopt;
  return session_->sample_of_world(session_->world_of_pixel(px));
}

std::vector<vision::Detection> PushWorkbench::detect_all(vision::DetectMethod method) const {
  if (busy_.load() || !calibrated_.load()) return {};
  vision::DetectOptions o;
  o.method = method;
  o.expected_radius_px = setup_.params.particle.radius_m / scale_m_per_px();
  return vision::detect_all(frozen_, o);
}

std::optional<PushPlanView> PushWorkbench::plan(const std::vector<PushPick>& picks, std::string& why,
                                                const std::vector<Vector2d>& obstacles_px) const {
  if (busy_.load()) {
    why = "busy";
    return std::nullopt;
  }
  PushPlanView v;
  std::vector<tasks::PlannerParticle> particles;
  for (std::size_t i = 0; i < picks.size(); ++i) {
    particles.push_back({session_->world_of_pixel(picks[i].center_px), setup_.params.particle.radius_m,
                         picks[i].target_px.has_value()});
    v.pick_of_particle.push_back(int(i));
    if (picks[i].target_px) v.targets_px.push_back(*picks[i].target_px);
  }
  // Obstacles only: no planner particle maps to a pick (no move is theirs).
  for (const Vector2d& o : obstacles_px)
    particles.push_back({session_->world_of_pixel(o), setup_.params.particle.radius_m, false});
  if (v.targets_px.empty()) {
    why = "no target yet: click a particle, then where it should go";
    return std::nullopt;
  }
  std::vector<Vector2d> targets_w;
  for (const Vector2d& t : v.targets_px) targets_w.push_back(session_->world_of_pixel(t));
  const tasks::PlannerOptions po(setup_.params.tip.radius_m);
  v.plan = tasks::plan_assembly(particles, targets_w, po);
  if (!v.plan.feasible) why = v.plan.why;
  return v;
}

// ------------------------------------------------ T3 for every leg
// The session steps each leg (AssemblySession::start_leg, step_leg); this
// loop paces it to `speed` times real time and publishes it live.
void PushWorkbench::run_job(PushPlanView view, std::vector<PushPick> picks, vision::DetectMethod method) {
  const tasks::VirtualTaskRig& rig = session_->rig();
  const vision::OmFrame& frame = session_->frame_calibration();
  const Vector2d frozen_stage = session_->frozen_stage_m();
  const double ra = setup_.params.particle.radius_m;
  vision::DetectOptions od;
  od.method = method;
  od.expected_radius_px = ra / frame.scale_m_per_px;
  std::uint64_t frame_seed = setup_.seed * 7919 + 1000;
  auto camera_now = [&] {
    return vision::render_om_frame(setup_.camera, rig.tip_over_sample_m(), rig.particle_states(), std::nullopt, frame_seed++);
  };
  const auto stage_shift_px = [&] {
    const Vector3d& ref = session_->reference();
    return frame.pixel_delta(Vector2d(ref.x(), ref.y()) - frozen_stage);
  };
  int legs_total = 0;
  for (const auto& m : view.plan.moves) legs_total += int(m.legs.size());
  int leg_number = 0;
  for (std::size_t mi = 0; mi < view.plan.moves.size(); ++mi) {
    const tasks::PlannedMove& m = view.plan.moves[mi];
    const int pick = view.pick_of_particle[std::size_t(m.particle)];
    for (std::size_t li = 0; li < m.legs.size(); ++li) {
      const tasks::PushLeg& leg = m.legs[li];
      if (abort_.load()) return;
      PushLegReport rep;
      rep.move = int(mi), rep.leg = int(li), rep.legs = int(m.legs.size()), rep.pick = pick;
      rep.goal_px = session_->pixel_of_world(leg.to_m);
      // Freeze the image, click on the particle where it should be, push.
      session_->start_leg(leg, ra, camera_now(), method);
      const AssemblySession::RunningLeg& running = session_->leg();
      const tasks::PushTask& t3 = running.task;
      const physics::PushPredictor& predictor = *running.predictor;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        live_.pushing_pick = pick, live_.move = int(mi), live_.leg = int(li), live_.legs_total = legs_total;
        live_.predicted = live_.model_started = false;
        live_.trace_t_s.clear(), live_.trace_measured_V.clear(), live_.trace_model_V.clear();
      }
      const double sim0 = rig.read().time_s;
      const auto wall0 = Clock::now();
      auto last_publish = wall0 - std::chrono::seconds(1), next_frame = wall0;
      std::vector<double> tt, tv, tm;  // the deflection trace, 100 Hz
      std::size_t published_trace = 0;
      while (session_->step_leg()) {
        const long tick = running.ticks;
        const double sim = rig.read().time_s - sim0;
        if (t3.pushing() && tick % 10 == 0) {
          tt.push_back(sim);
          tv.push_back(rig.read().deflection_V);
          tm.push_back(predictor.started() ? predictor.model_zeta_z_m() / running.settings.scale_m_per_V : 0.0);
        }
        if (tick % 10) continue;
        if (abort_.load()) session_->abort();
        // Pace: `speed` simulated seconds per wall second.
        const double speed = speed_.load();
        if (speed > 0)
          while (sim > speed * seconds_since(wall0) && !abort_.load())
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        const auto now = Clock::now();
        if (now >= next_frame) {
          // To the camera thread, with the marks of this instant (a frame
          // costs tens of ms; the 3-D view's model moves at 30 Hz).
          CameraPost post;
          post.tip_over_sample_m = rig.tip_over_sample_m();
          post.particles = rig.particle_states();
          post.shift_px = stage_shift_px();
          post.predicted = predictor.started();
          if (predictor.started()) {
            post.predicted_px = session_->pixel_of_world(predictor.model_position_m());
            post.hxy_px = session_->pixel_of_world(predictor.hxy_position_m());
            post.predicted_pushed_m = predictor.model_pushed_m();
          }
          post_frame(std::move(post));
          next_frame = now + std::chrono::milliseconds(66);
        }
        if (std::chrono::duration<double>(now - last_publish).count() < kPublishWall_s) continue;
        last_publish = now;
        std::ostringstream a;
        a << "T3 push " << (leg_number + 1) << "/" << legs_total << ": step " << t3.step() << ", " << t3.phase_name();
        std::lock_guard<std::mutex> lock(mutex_);
        live_.activity = a.str();
        live_.tip_over_sample_m = rig.tip_over_sample_m();
        live_.tip_height_m = rig.tip_above_substrate_m();
        live_.deflection_V = rig.read().deflection_V;
        live_.sim_time_s = rig.read().time_s;
        live_.real_time_factor = sim / std::max(seconds_since(wall0), 1e-6);
        live_.truth = rig.particles();
        live_.model_started = predictor.started();
        live_.shift_now_px = stage_shift_px();
        if (predictor.started()) {
          live_.predicted_m = session_->sample_of_world(predictor.model_position_m());
          live_.predicted_now_px = session_->pixel_of_world(predictor.model_position_m());
        }
        live_.trace_t_s.insert(live_.trace_t_s.end(), tt.begin() + long(published_trace), tt.end());
        live_.trace_measured_V.insert(live_.trace_measured_V.end(), tv.begin() + long(published_trace), tv.end());
        live_.trace_model_V.insert(live_.trace_model_V.end(), tm.begin() + long(published_trace), tm.end());
        published_trace = tt.size();
      }
      if (session_->aborted()) return;
      rep.failed = t3.failed() || !t3.finished();
      if (rep.failed) rep.why = t3.finished() ? t3.result().failure : "the push did not finish";
      rep.simulated_s = rig.read().time_s - sim0;
      rep.wall_s = seconds_since(wall0);
      rep.predicted_px = session_->pixel_of_world(predictor.model_position_m());
      rep.predicted_m = session_->sample_of_world(predictor.model_position_m());
      // The post-push image (the stage is back at the frozen position).
      const core::Image after = camera_now();
      const vision::Detection da = vision::detect_particle(after, rep.predicted_px, od);
      rep.detected = da.found;
      if (da.found) {
        rep.detected_px = da.center_px;
        const Vector2d w = session_->world_of_pixel(da.center_px);
        rep.predicted_vs_detected_m = (predictor.model_position_m() - w).norm();
        rep.error_m = (w - leg.to_m).norm();
        // The simulation's truth: the rig particle nearest to the detection.
        const Vector2d q = session_->sample_of_world(w), goal = session_->sample_of_world(leg.to_m);
        rep.detected_m = q;
        double best = 1e300;
        for (const auto& p : rig.particles())
          if ((p.center_m - q).norm() < best) best = (p.center_m - q).norm(), rep.true_error_m = (p.center_m - goal).norm();
        picks[std::size_t(pick)].center_px = da.center_px;
      } else if (!rep.failed) {
        rep.why = "not found in the post-push image (" + da.why + ")";
      }
      frozen_ = after;
      flush_camera();
      publish_frame(after, Vector2d::Zero());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        live_.legs.push_back(rep);
        live_.truth = rig.particles();
        live_.tip_over_sample_m = rig.tip_over_sample_m();
        live_.predicted_m = session_->sample_of_world(predictor.model_position_m());
        live_.predicted_px = rep.predicted_px;
        live_.trace_t_s = tt, live_.trace_measured_V = tv, live_.trace_model_V = tm;
      }
      ++leg_number;
      if (rep.failed) break;
    }
  }
}

}  // namespace telenano::tasks
