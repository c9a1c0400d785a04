#include "app/tasks/assembly_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "app/edge/png_file.hpp"
#include "app/tasks/assembly_pictures.hpp"
#include "app/tasks/tip_calibration.hpp"
#include "app/vision/overlay.hpp"
#include "physics/core/error.hpp"
#include "physics/core/seeded_random.hpp"
#include "physics/pushing/push_predictor.hpp"

namespace telenano::tasks {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

json::Value vec(const Vector2d& v) { return json::Array{json::Value(v.x()), json::Value(v.y())}; }

}  // namespace

struct AssemblySession::Impl {
  core::SeededRandom rng{1};
  std::vector<std::unique_ptr<physics::PushModel>> nominal;  // per particle: the predictive display's model
  std::vector<double> hxy_settle;
  // For the pictures.
  std::vector<vision::FrameObservation> scan_obs;
  std::vector<double> tilt_s[2], tilt_z[2];
  std::optional<tasks::SurfaceTilt> tilt;
  core::HeightMap tip_afm;
  Vector2d tip_afm_centroid{0, 0};
  // The live push being pictured.
  int picture_leg = -1;
  std::vector<double> picture_at_s;
  double push_started_s = 0;
  std::vector<std::string> pictures;
  std::vector<Vector2d> picture_targets_px;
  std::vector<double> trace_t, trace_V, trace_model_V;
};

tasks::VirtualRigConfig rig_config_of(const AssemblySetup& setup) {
  tasks::VirtualRigConfig c;
  c.params = setup.rig_params.value_or(setup.params);
  for (const auto& p : setup.sample.particles) c.particles.push_back({Vector2d(p.x_m, p.y_m), p.radius_m});
  c.substrate = setup.sample.substrate;
  const double w = setup.sample.surface.xreal_m;
  c.tip_over_sample_m = setup.tip_over_sample_m.value_or(Vector2d(0.5 * w, -3e-6));
  c.start_height_m = 4e-6;  // above every particle (2 R_a <= 2 um)
  c.seed = setup.seed;
  c.cantilever_angle_deg = setup.camera.cantilever_angle_deg;  // the beam the camera sees
  return c;
}

AssemblySession::AssemblySession(const AssemblySetup& setup)
    : setup_(setup), rig_config_(rig_config_of(setup)), impl_(std::make_unique<Impl>()) {
  impl_->rng = core::SeededRandom(setup.seed ^ 0xa55e5b1eULL);
  if (setup.remote_slave) {
    // Across the link: the rig is the slave's; the tasks' z starts at 0 where it is.
    if (!setup.remote_world) throw InputError("assembly across the link: no world to see it by");
    world_ = setup.remote_world;
    const Vector3d at = world_->view().stage_true_m;
    slave_rig_ = std::make_unique<tasks::SlaveTaskRig>(*setup.remote_slave, Vector3d(at.x(), at.y(), 0.0),
                                                       setup.params.electronics.noise_pp_V);
    stage_ = slave_rig_.get();
  } else {
    rig_ = std::make_unique<tasks::VirtualTaskRig>(rig_config_);
    local_world_ = std::make_unique<tasks::LocalTaskWorld>(*rig_, setup.camera);
    world_ = local_world_.get();
    stage_ = rig_.get();
  }
  if (setup.daq_rig && rig_) {
    daq_ = tasks::open_rig_daq(*rig_, *setup.daq_rig, setup.seed);
    const Vector3d at = rig_->stage_true_m();  // the tasks' z starts at 0
    slave_rig_ = std::make_unique<tasks::SlaveTaskRig>(*daq_.slave, Vector3d(at.x(), at.y(), 0.0),
                                                       setup.params.electronics.noise_pp_V);
    stage_ = slave_rig_.get();
  }
  const Vector3d s = stage_->read().stage_m;
  ref_ = Vector3d(s.x(), s.y(), 0.0);
  frozen_stage_ = Vector2d(s.x(), s.y());
  // The nominal models (the same set: the display predicts with the rig's
  // own physics; the comparison with the image shows what it misses).
  const std::vector<tasks::RigParticle>& particles = rig_config_.particles;
  for (const tasks::RigParticle& rp : particles) {
    physics::Params p = setup.params;
    p.particle.radius_m = rp.radius_m;
    impl_->nominal.push_back(
        std::make_unique<physics::PushModel>(physics::make_push_model(p, rig_config_.push_options)));
  }
  const double ra = particles.empty() ? setup.params.particle.radius_m : particles[0].radius_m;
  physics::Params p0 = setup.params;
  p0.particle.radius_m = ra;
  settings_ = tasks::task_settings_for(p0, physics::make_push_model(p0));
  settings_.control = setup.control;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const tasks::TaskSettings si = tasks::task_settings_for(setup.params, *impl_->nominal[i]);
    impl_->hxy_settle.push_back(si.hxy_settle_m);
  }
  frame_ = setup.camera.frame;
  tip_px_ = setup.camera.tip_pixel();
}

AssemblySession::~AssemblySession() = default;

Vector2d AssemblySession::world_of_pixel(const Vector2d& px) const { return frame_.world_delta(px - tip_px_); }
Vector2d AssemblySession::pixel_of_world(const Vector2d& w) const { return tip_px_ + frame_.pixel_delta(w); }
Vector2d AssemblySession::sample_of_world(const Vector2d& w) const {
  return w + tasks::VirtualTaskRig::sample_under_tip(rig_config_, frozen_stage_);
}

core::Image AssemblySession::frame(const std::optional<vision::Roi>& roi) {
  return world_->om_frame(roi, impl_->rng.next_u64());
}

Vector2d AssemblySession::simulated_click(const Vector2d& sample_m, double radius_m) {
  const Vector2d px = setup_.camera.pixel_of(sample_m, world_->view().tip_over_sample_m);
  const double r = setup_.click_spread * radius_m / setup_.camera.frame.scale_m_per_px * std::sqrt(impl_->rng.uniform());
  const double a = 2 * kPi * impl_->rng.uniform();
  return px + r * Vector2d(std::cos(a), std::sin(a));
}

void AssemblySession::publish(const char* activity, int pushing, const physics::PushPredictor* predictor, bool force) {
  if (!on_progress_) return;
  const double t = stage_->read().time_s;
  if (!force && t - last_progress_s_ < progress_interval_s_) return;
  last_progress_s_ = t;
  WorldView view = world_->view();
  SessionProgress s;
  s.time_s = t;
  s.activity = activity;
  s.tip_over_sample_m = view.tip_over_sample_m;
  s.tip_height_m = view.tip_above_substrate_m;
  s.deflection_V = stage_->read().deflection_V;
  s.particles = std::move(view.particles);
  s.pushing = pushing;
  if (predictor && predictor->started()) {
    s.predicted = true;
    s.predicted_model_m = sample_of_world(predictor->model_position_m());
    s.predicted_hxy_m = sample_of_world(predictor->hxy_position_m());
  }
  s.targets_m = setup_.targets_m;
  if (!on_progress_(s)) aborted_ = true;
}

void AssemblySession::tick_rig() {
  stage_->step(kTaskTick_s, ref_);
  if (slave_rig_ && slave_rig_->faulted() && !slave_fault_) slave_fault_ = aborted_ = true;
}

void AssemblySession::finish_retreat() {
  if (!slave_rig_) return;
  // The slave's retreat ramps z away at its own speed: 10 simulated seconds
  // is far more than any retreat distance the rig file allows needs.
  for (int i = 0; i < 10000 && !slave_rig_->slave().status().retreated; ++i) stage_->step(kTaskTick_s, ref_);
}

template <class Task>
void AssemblySession::run_task(Task& task, const char* activity, long limit) {
  for (long ticks = 0; !task.finished() && !aborted_ && ticks < limit; ++ticks) {
    ref_ = task.tick(kTaskTick_s, stage_->read());
    tick_rig();
    publish(activity, -1, nullptr);
  }
}

// ------------------------------------------------ one T3 leg
void AssemblySession::start_leg(const tasks::PushLeg& leg, double ra, const core::Image& image,
                                vision::DetectMethod method) {
  // The predictive display's model for this radius (the rig particles' own,
  // or one made for it).
  std::size_t model = 0;
  while (model < impl_->nominal.size() && impl_->nominal[model]->particle_radius_m != ra) ++model;
  if (model == impl_->nominal.size()) {
    physics::Params p = setup_.params;
    p.particle.radius_m = ra;
    impl_->nominal.push_back(
        std::make_unique<physics::PushModel>(physics::make_push_model(p, rig_config_.push_options)));
    impl_->hxy_settle.push_back(tasks::task_settings_for(setup_.params, *impl_->nominal.back()).hxy_settle_m);
  }
  leg_ = std::make_unique<RunningLeg>(settings_);
  RunningLeg& l = *leg_;
  l.settings.hxy_settle_m = impl_->hxy_settle[model];
  l.predictor = std::make_unique<physics::PushPredictor>(*impl_->nominal[model], l.settings.hxy_settle_m,
                                                         0.5 * l.settings.scale_m_per_V * l.settings.noise_pp_V,
                                                         rig_config_.cantilever_angle_deg * kPi / 180);
  // Click on the particle where it should be.
  vision::DetectOptions od;
  od.method = method;
  od.expected_radius_px = ra / frame_.scale_m_per_px;
  const vision::Detection d = vision::detect_particle(image, pixel_of_world(leg.from_m), od);
  l.from_world_m = d.found ? world_of_pixel(d.center_px) : leg.from_m;
  tasks::PushTaskInput in(setup_.params.tip.radius_m, ra);
  in.tip_M_m = Vector2d::Zero();
  in.particle_O_m = l.from_world_m;
  in.target_T_m = leg.to_m;
  in.frozen_stage_m = frozen_stage_;
  in.parked_z_m = parked_z_;
  in.parked_at_m = parked_at_;
  l.task.start(in, l.settings, ref_, l.predictor.get());
  l.start_s = stage_->read().time_s;
}

bool AssemblySession::step_leg() {
  RunningLeg& l = *leg_;
  if (aborted_ || l.over()) return false;
  ++l.ticks;
  ref_ = l.task.tick(kTaskTick_s, stage_->read());
  tick_rig();
  return true;
}

void AssemblySession::move_stage_to(const Vector2d& xy, const char* activity) {
  tasks::MoveTask t2;
  t2.start(ref_, xy - Vector2d(ref_.x(), ref_.y()), settings_);
  run_task(t2, activity);
}

// ------------------------------------------------ 1. coordinate frame
json::Value AssemblySession::calibrate_frame() {
  json::Value out;
  // The particle nearest to the middle of the field, clear of the others.
  const WorldView view = world_->view();
  const auto& ps = view.particles;
  if (ps.empty()) throw InputError("frame calibration: the sample has no particle to track");
  int pick = -1;
  double best = 1e300;
  const Vector2d middle(0.5 * setup_.camera.width, 0.6 * setup_.camera.height);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double nearest = 1e300;
    for (std::size_t j = 0; j < ps.size(); ++j)
      if (j != i) nearest = std::min(nearest, (ps[i].center_m - ps[j].center_m).norm());
    if (nearest < 4 * ps[i].radius_m + 2e-6) continue;  // the scan would bring a neighbour into its window
    const double d = (setup_.camera.pixel_of(ps[i].center_m, view.tip_over_sample_m) - middle).norm();
    if (d < best) best = d, pick = int(i);
  }
  if (pick < 0) pick = 0;
  const double r_px = ps[std::size_t(pick)].radius_m / setup_.camera.frame.scale_m_per_px;
  vision::DetectOptions o;
  o.method = vision::DetectMethod::components;
  o.expected_radius_px = r_px;
  // Fig. 7.7: a 5 x 5 scan in 1 um steps, in a snake so each move is one step.
  const Vector2d start(ref_.x(), ref_.y());
  std::vector<Vector2d> grid = vision::calibration_scan_positions(start, 1e-6, 5);
  for (int row = 1; row < 5; row += 2) std::reverse(grid.begin() + row * 5, grid.begin() + row * 5 + 5);
  Vector2d click = simulated_click(ps[std::size_t(pick)].center_m, ps[std::size_t(pick)].radius_m);
  impl_->scan_obs.clear();
  const int half = int(std::ceil(3 * r_px)) + 16;
  for (const Vector2d& x : grid) {
    move_stage_to(x, "frame calibration: controlled xy scan (Fig. 7.7)");
    if (aborted_) return out;
    const vision::Roi roi{int(click.x()) - half, int(click.y()) - half, 2 * half, 2 * half};
    const core::Image img = frame(roi);
    const vision::Detection d = vision::detect_particle(img, click - Vector2d(roi.x0, roi.y0), o);
    if (!d.found) throw InputError("frame calibration: lost the tracked particle (" + d.why + ")");
    click = d.center_px + Vector2d(roi.x0, roi.y0);
    impl_->scan_obs.push_back({x, click});
  }
  move_stage_to(start, "frame calibration: back");
  if (aborted_) return out;
  const vision::FrameCalibration cal = vision::calibrate_om_frame(impl_->scan_obs);
  const vision::OmFrame& truth = setup_.camera.frame;
  out["particle"] = pick;
  out["points"] = int(impl_->scan_obs.size());
  out["step_m"] = 1e-6;
  out["scale_m_per_px"] = cal.frame.scale_m_per_px;
  out["phi_deg"] = cal.frame.phi_rad * 180 / kPi;
  out["gamma_deg"] = cal.frame.gamma_rad * 180 / kPi;
  out["mirrored"] = cal.frame.mirrored;
  out["rms_residual_m"] = cal.rms_residual_m;
  out["max_residual_m"] = cal.max_residual_m;
  out["rms_residual_px"] = cal.rms_residual_px;
  out["scale_stderr_m_per_px"] = cal.scale_stderr_m_per_px;
  out["phi_stderr_deg"] = cal.phi_stderr_rad * 180 / kPi;
  out["gamma_stderr_deg"] = cal.gamma_stderr_rad * 180 / kPi;
  out["scale_error_m_per_px"] = cal.frame.scale_m_per_px - truth.scale_m_per_px;
  out["phi_error_deg"] = (cal.frame.phi_rad - truth.phi_rad) * 180 / kPi;
  out["gamma_error_deg"] = (cal.frame.gamma_rad - truth.gamma_rad) * 180 / kPi;
  json::Array a;
  const Eigen::Matrix3d m = cal.frame.eq_7_14_matrix(setup_.camera.width);
  for (int r = 0; r < 2; ++r) a.push_back(json::Array{json::Value(m(r, 0)), json::Value(m(r, 1)), json::Value(m(r, 2))});
  out["eq_7_14_A"] = a;
  if (setup_.calibrate) frame_.scale_m_per_px = cal.frame.scale_m_per_px, frame_.phi_rad = cal.frame.phi_rad,
                        frame_.gamma_rad = cal.frame.gamma_rad, frame_.mirrored = cal.frame.mirrored;
  return out;
}

// ------------------------------------------------ 2. surface tilt
json::Value AssemblySession::calibrate_tilt() {
  // Two lines in the particle-free margin above the sample (where the tip
  // starts): along x, then along y away from the sample. The tip travels
  // over the sample by -(stage travel).
  const double length = 20e-6;
  const Vector2d start(ref_.x(), ref_.y());
  const Vector2d lines[2][2] = {{Vector2d(length / 2, 0), Vector2d(-length, 0)},   // (start offset, travel) x
                                {Vector2d(0, 0), Vector2d(0, length)}};             // y: tip goes to -y (away)
  for (int k = 0; k < 2; ++k) {
    move_stage_to(start + lines[k][0], k == 0 ? "tilt calibration: to the x line" : "tilt calibration: to the y line");
    tasks::ContactLineScan scan;
    scan.start(ref_, lines[k][1], 101, settings_, 2e-6, 2.5e-6);
    run_task(scan, k == 0 ? "tilt calibration: contact-mode line along x" : "tilt calibration: contact-mode line along y");
    if (aborted_) return {};
    if (scan.failed()) throw InputError("tilt calibration: the contact-mode line failed");
    impl_->tilt_s[k].clear(), impl_->tilt_z[k].clear();
    const Vector2d axis = k == 0 ? Vector2d(1, 0) : Vector2d(0, 1);
    for (std::size_t i = 0; i < scan.height_m().size(); ++i) {
      // Position of the tip over the sample along the axis, from the stage.
      impl_->tilt_s[k].push_back(-(scan.stage_m()[i] - scan.stage_m()[0]).dot(axis));
      impl_->tilt_z[k].push_back(scan.height_m()[i]);
    }
  }
  move_stage_to(start, "tilt calibration: back");
  if (aborted_) return {};
  const tasks::SurfaceTilt t =
      tasks::calibrate_surface_tilt(impl_->tilt_s[0], impl_->tilt_z[0], impl_->tilt_s[1], impl_->tilt_z[1]);
  impl_->tilt = t;
  if (setup_.calibrate) settings_.tilt = t;
  json::Value out;
  const double true_x = std::atan(setup_.sample.substrate.bx), true_y = std::atan(setup_.sample.substrate.by);
  out["phi_x_deg"] = t.phi_x_rad * 180 / kPi;
  out["phi_y_deg"] = t.phi_y_rad * 180 / kPi;
  out["phi_x_error_deg"] = (t.phi_x_rad - true_x) * 180 / kPi;
  out["phi_y_error_deg"] = (t.phi_y_rad - true_y) * 180 / kPi;
  out["x_line_rms_residual_m"] = t.x_line.rms_residual_m;
  out["y_line_rms_residual_m"] = t.y_line.rms_residual_m;
  out["points_per_line"] = int(impl_->tilt_s[0].size());
  out["line_length_m"] = length;
  if (!setup_.calibrate) {
    tasks::SurfaceTilt truth;
    truth.phi_x_rad = true_x, truth.phi_y_rad = true_y;
    settings_.tilt = truth;
  }
  return out;
}

// ------------------------------------------------ 3. tip position
json::Value AssemblySession::calibrate_tip() {
  const WorldView view = world_->view();
  const auto& ps = view.particles;
  if (ps.empty()) throw InputError("tip calibration: the sample has no particle");
  const Vector2d start(ref_.x(), ref_.y());
  const Vector2d q_tip = tasks::VirtualTaskRig::sample_under_tip(rig_config_, start);
  // The particle nearest to the tip; the operator's guess of the tip pixel.
  int pick = 0;
  for (std::size_t i = 1; i < ps.size(); ++i)
    if ((ps[i].center_m - q_tip).norm() < (ps[std::size_t(pick)].center_m - q_tip).norm()) pick = int(i);
  const double ra = ps[std::size_t(pick)].radius_m;
  const Vector2d guess = setup_.camera.tip_pixel() + setup_.tip_guess_offset_px;
  vision::DetectOptions o;
  o.method = setup_.method == vision::DetectMethod::threshold ? vision::DetectMethod::components : setup_.method;
  o.expected_radius_px = ra / frame_.scale_m_per_px;
  // T2: bring it 8 um beyond the tip (clear of the cantilever's end, which
  // reaches 5 um past the tip), as the thesis brings one near the end.
  Vector2d click = simulated_click(ps[std::size_t(pick)].center_m, ra);
  vision::Detection d = vision::detect_particle(frame(), click, o);
  if (!d.found) throw InputError("tip calibration: the particle is not visible (" + d.why + ")");
  const Vector2d wanted_rel(0, 8e-6);  // on the sample, from the tip (the beam points to -y)
  const Vector2d wanted_px = guess + frame_.pixel_delta(wanted_rel);
  const Vector2d move = frame_.world_delta(wanted_px - d.center_px);
  move_stage_to(start + move, "tip calibration: T2, particle to the cantilever's end");
  if (aborted_) return {};
  click = d.center_px + frame_.pixel_delta(move);
  d = vision::detect_particle(frame(), click, o);
  if (!d.found) throw InputError("tip calibration: lost the particle after the move (" + d.why + ")");
  // Tapping-mode image 15 x 15 um around where the particle should be.
  physics::ScanOptions scan;
  scan.mode = physics::ScanMode::tapping;
  scan.tip = physics::TipShape::sphere(setup_.params.tip.radius_m);
  scan.noise_m = 1e-9;
  scan.seed = setup_.seed;
  const Vector2d q_tip_now = tasks::VirtualTaskRig::sample_under_tip(rig_config_, Vector2d(ref_.x(), ref_.y()));
  const Vector2d scan_center = q_tip_now + wanted_rel;  // known: the scan is programmed relative to the tip
  impl_->tip_afm = world_->afm_image(scan_center, 15e-6, 256, scan);
  // The particle T2 brought to the middle of the image (another, as high,
  // may lie at its edge).
  const tasks::HeightCentroid c = tasks::height_threshold_centroid(impl_->tip_afm, 0.5, scan_center);
  if (!c.found) throw InputError("tip calibration: no particle in the AFM image");
  impl_->tip_afm_centroid = c.center_m;
  // The particle relative to the tip on the sample, from the image alone.
  const Vector2d rel = (c.center_m - scan_center) + wanted_rel;
  const Vector2d m_general = tasks::tip_pixel(frame_, d.center_px, rel);
  const Vector2d m_printed = tasks::eq_7_15_tip_pixel(d.center_px, rel, frame_.scale_m_per_px);
  const Vector2d m_true = setup_.camera.tip_pixel();
  move_stage_to(start, "tip calibration: back");
  if (aborted_) return {};
  json::Value out;
  out["particle"] = pick;
  out["particle_pixel"] = vec(d.center_px);
  out["particle_from_tip_m"] = vec(rel);
  out["afm_image_size_m"] = 15e-6;
  out["afm_threshold_pixels"] = int(c.pixels);
  out["tip_pixel"] = vec(m_general);
  out["tip_pixel_guess"] = vec(guess);
  out["tip_pixel_error_px"] = (m_general - m_true).norm();
  out["tip_position_error_m"] = (m_general - m_true).norm() * setup_.camera.frame.scale_m_per_px;
  out["eq_7_15_printed_tip_pixel"] = vec(m_printed);
  out["eq_7_15_printed_error_px"] = (m_printed - m_true).norm();
  tip_px_ = setup_.calibrate ? m_general : m_true;
  return out;
}

// ------------------------------------------------ 4. T1
json::Value AssemblySession::park() {
  tasks::ParkTask t1;
  t1.start(ref_, settings_);
  run_task(t1, "T1: park R_a above the substrate");
  if (aborted_) return {};
  if (t1.failed()) throw InputError("T1 found no surface");
  parked_z_ = t1.parked_z_m();
  parked_at_ = Vector2d(ref_.x(), ref_.y());
  parked_ = true;
  if (slave_rig_) {
    // The rig's soft limit from this approach (docs/rig.md "Safety"): the
    // contact plus the rig file's margin, plus what the calibrated tilt
    // lowers the substrate across the field (the pushes go anywhere in it).
    const double slope = settings_.tilt ? std::max(std::abs(std::tan(settings_.tilt->phi_x_rad)),
                                                   std::abs(std::tan(settings_.tilt->phi_y_rad)))
                                        : 0.0;
    const double field_m = std::hypot(setup_.sample.surface.xreal_m, setup_.sample.surface.yreal_m);
    const double contact_m = t1.contact_z_m() + slope * field_m;
    if (setup_.daq_rig)
      slave_rig_->set_soft_limit(contact_m + setup_.daq_rig->limits.beyond_contact_m);
    else if (setup_.remote_soft_limit)  // the slave's end adds its own rig file's margin
      setup_.remote_soft_limit(slave_rig_->slave_z(contact_m));
  }
  frozen_stage_ = parked_at_;
  json::Value out;
  out["h_set_m"] = settings_.park_height_m;
  out["zeta_set_V"] = settings_.surface_threshold_V;
  out["held_deflection_m"] = t1.held_deflection_m();
  const double height_m = world_->view().tip_above_substrate_m;
  out["tip_height_m"] = height_m;
  out["parking_error_m"] = height_m - settings_.park_height_m;
  // Lift for the pushes (each T3 starts from the lifted tip).
  return out;
}

// ------------------------------------------------ the whole pipeline
AssemblyResult AssemblySession::run(const ProgressCallback& on_progress, double interval) {
  AssemblyResult result = run_pipeline(on_progress, interval);
  result.slave_fault = slave_fault_;
  if (slave_fault_) finish_retreat();
  return result;
}

AssemblyResult AssemblySession::run_pipeline(const ProgressCallback& on_progress, double interval) {
  on_progress_ = on_progress;
  progress_interval_s_ = interval;
  const auto wall0 = std::chrono::steady_clock::now();
  AssemblyResult result;
  json::Value& rep = result.report;
  const bool pictures = !setup_.images_dir.empty();
  if (pictures) std::filesystem::create_directories(setup_.images_dir);
  auto save = [&](const core::Image& img, const std::string& name) {
    edge::write_png(img, setup_.images_dir + "/" + name);
    impl_->pictures.push_back(name);
  };

  const std::pair<const char*, json::Value (AssemblySession::*)()> steps[] = {
      {"frame_calibration", &AssemblySession::calibrate_frame},
      {"tilt_calibration", &AssemblySession::calibrate_tilt},
      {"tip_calibration", &AssemblySession::calibrate_tip},
      {"park", &AssemblySession::park}};
  for (const auto& [key, step] : steps) {
    rep[key] = (this->*step)();
    if (aborted_) return result.aborted = true, result;
  }

  // 5. The frozen image: clicks on every particle, then the targets.
  const core::Image frozen = frame();
  WorldView view = world_->view();  // refreshed after each leg
  const auto& ps = view.particles;
  std::vector<tasks::PlannerParticle> planner;
  std::vector<int> planner_to_rig;
  json::Array detections;
  vision::DetectOptions o;
  o.method = setup_.method;
  std::vector<Vector2d> region_points{tip_px_};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    o.expected_radius_px = ps[i].radius_m / frame_.scale_m_per_px;
    const Vector2d click = simulated_click(ps[i].center_m, ps[i].radius_m);
    const vision::Detection d = vision::detect_particle(frozen, click, o);
    json::Value dj;
    dj["particle"] = int(i);
    dj["found"] = d.found;
    const Vector2d truth_px = setup_.camera.pixel_of(ps[i].center_m, view.tip_over_sample_m);
    region_points.push_back(truth_px);
    if (pictures && i == 0) {
      // The three detectors at the same click, close up.
      std::vector<DetectorMark> marks;
      for (vision::DetectMethod m : {vision::DetectMethod::threshold, vision::DetectMethod::components, vision::DetectMethod::ellipse}) {
        vision::DetectOptions om = o;
        om.method = m;
        const vision::Detection dm = vision::detect_particle(frozen, click, om);
        std::ostringstream name;
        name.precision(3);
        name << vision::detect_method_name(m) << ": " << (dm.found ? (dm.center_px - truth_px).norm() : -1.0) << " px";
        marks.push_back({name.str(), dm.center_px, dm.found});
      }
      save(picture_detection(frozen, truth_px, click, marks), "om-detect.png");
    }
    if (d.found) {
      dj["pixel"] = vec(d.center_px);
      dj["pixel_error_px"] = (d.center_px - truth_px).norm();
      const Vector2d w = world_of_pixel(d.center_px);
      dj["position_error_m"] = (sample_of_world(w) - ps[i].center_m).norm();
      planner.push_back({w, ps[i].radius_m, true});
      planner_to_rig.push_back(int(i));
    } else {
      dj["why"] = d.why;
    }
    detections.push_back(dj);
  }
  rep["detections"] = detections;
  std::vector<Vector2d> targets_world, targets_px;
  for (const Vector2d& t : setup_.targets_m) {
    targets_px.push_back(setup_.camera.pixel_of(t, view.tip_over_sample_m));
    targets_world.push_back(world_of_pixel(targets_px.back()));
    region_points.push_back(targets_px.back());
  }
  tasks::PlannerOptions po(setup_.params.tip.radius_m);
  po.cantilever_angle_rad = rig_config_.cantilever_angle_deg * kPi / 180;
  const tasks::AssemblyPlan plan = tasks::plan_assembly(planner, targets_world, po);
  result.feasible = plan.feasible;
  json::Value pj;
  pj["feasible"] = plan.feasible;
  if (!plan.feasible) pj["why"] = plan.why;
  pj["clearance_m"] = plan.clearance_m;
  pj["total_push_m"] = plan.total_push_m;
  json::Array moves;
  std::vector<PictureLeg> picture_legs;
  int order = 0;
  for (const auto& m : plan.moves) {
    json::Value mj;
    mj["particle"] = planner_to_rig[std::size_t(m.particle)];
    mj["target"] = m.target;
    mj["length_m"] = m.length_m;
    json::Array legs;
    if (!m.legs.empty()) ++order;
    for (std::size_t li = 0; li < m.legs.size(); ++li) {
      const auto& l = m.legs[li];
      json::Value lj;
      lj["from_m"] = vec(sample_of_world(l.from_m));
      lj["to_m"] = vec(sample_of_world(l.to_m));
      lj["approach_deg"] = l.approach_angle_rad * 180 / kPi;
      lj["push_direction_deg"] = l.push_direction_rad * 180 / kPi;
      legs.push_back(lj);
      picture_legs.push_back({pixel_of_world(l.from_m), pixel_of_world(l.to_m), pixel_of_world(l.landing_point_m),
                              li == 0 ? order : 0});
    }
    mj["legs"] = legs;
    moves.push_back(mj);
  }
  pj["moves"] = moves;
  rep["plan"] = pj;
  for (const PictureLeg& l : picture_legs) region_points.insert(region_points.end(), {l.from, l.to, l.landing});
  const PictureRegion region = region_around(region_points, 30, setup_.camera.width, setup_.camera.height);
  if (pictures) {
    std::vector<PictureParticle> shown;
    for (std::size_t k = 0; k < planner.size(); ++k)
      shown.push_back({planner_to_rig[k], pixel_of_world(planner[k].center_m), planner[k].radius_m / frame_.scale_m_per_px});
    save(picture_plan(frozen, shown, targets_px, picture_legs, tip_px_, region), "om-plan.png");
  }

  // 6. T3 for every leg.
  double trace_touch_s = -1;
  for (const auto& m : plan.moves) {
    const int rig_index = planner_to_rig[std::size_t(m.particle)];
    const double ra = ps[std::size_t(rig_index)].radius_m;
    for (std::size_t li = 0; li < m.legs.size(); ++li) {
      const tasks::PushLeg& leg = m.legs[li];
      LegResult lr;
      lr.particle = rig_index, lr.target = m.target, lr.leg = int(li);
      // Freeze the image, click on the particle where it should be, push.
      start_leg(leg, ra, frame(), setup_.method);
      const RunningLeg& running = *leg_;
      const tasks::PushTask& t3 = running.task;
      const physics::PushPredictor& predictor = *running.predictor;
      const tasks::TaskSettings& s = running.settings;
      lr.from_world_m = running.from_world_m;
      lr.to_world_m = leg.to_m;
      const double t0 = running.start_s;
      const bool picture_this = pictures && result.legs.empty() && setup_.predictive_frames > 0;
      int pictures_taken = 0;
      double push_t0 = -1;
      const double push_len_s = leg.length_m / s.push_speed_m_per_s;
      std::string activity;
      while (step_leg()) {
        std::ostringstream a;
        a << "T3 particle " << rig_index << ": step " << t3.step() << ", " << t3.phase_name();
        if (a.str() != activity) activity = a.str();
        publish(activity.c_str(), rig_index, &predictor);
        if (!picture_this || !t3.pushing()) continue;
        const double now = stage_->read().time_s - t0;
        impl_->trace_t.push_back(now);
        impl_->trace_V.push_back(stage_->read().deflection_V);
        impl_->trace_model_V.push_back(predictor.started() ? predictor.model_zeta_z_m() / s.scale_m_per_V : 0.0);
        if (predictor.started() && trace_touch_s < 0) trace_touch_s = now;
        if (t3.step() != 10) continue;
        if (push_t0 < 0) push_t0 = stage_->read().time_s;
        const double frac = (stage_->read().time_s - push_t0) / push_len_s;
        if (pictures_taken < setup_.predictive_frames &&
            frac >= (pictures_taken + 0.5) / double(setup_.predictive_frames)) {
          // The live OM view: what the camera sees, and the display's prediction.
          const Vector2d shift = frame_.pixel_delta(Vector2d(ref_.x(), ref_.y()) - frozen_stage_);
          std::ostringstream l;
          l.precision(2);
          l << std::fixed << "t = " << (stage_->read().time_s - push_t0) << " s   model " << predictor.model_pushed_m() * 1e6
            << " um   H_xy " << predictor.hxy_pushed_m() * 1e6 << " um";
          save(picture_predictive(frame(), pixel_of_world(predictor.model_position_m()) + shift,
                                  pixel_of_world(predictor.hxy_position_m()) + shift, pixel_of_world(leg.to_m) + shift,
                                  tip_px_, ra / frame_.scale_m_per_px, l.str()),
               "om-predictive-" + std::to_string(pictures_taken + 1) + ".png");
          ++pictures_taken;
        }
      }
      if (aborted_) return result.aborted = true, result;
      lr.task = t3.result();
      lr.failed = t3.failed();
      lr.simulated_s = stage_->read().time_s - t0;
      lr.predicted_model_m = sample_of_world(predictor.model_position_m());
      lr.predicted_hxy_m = sample_of_world(predictor.hxy_position_m());
      view = world_->view();
      lr.true_m = ps[std::size_t(rig_index)].center_m;
      // The post-push image: where did it go?
      const core::Image after = frame();
      vision::DetectOptions od = o;
      od.expected_radius_px = ra / frame_.scale_m_per_px;
      const vision::Detection da = vision::detect_particle(after, pixel_of_world(predictor.model_position_m()), od);
      lr.detected = da.found;
      if (da.found) lr.detected_m = sample_of_world(world_of_pixel(da.center_px));
      result.legs.push_back(lr);
      if (lr.failed) break;
    }
  }

  // Results per target.
  view = world_->view();
  json::Array particles;
  double sum2 = 0;
  for (std::size_t t = 0; t < setup_.targets_m.size(); ++t) {
    json::Value pjv;
    pjv["target"] = int(t);
    pjv["target_m"] = vec(setup_.targets_m[t]);
    if (!plan.feasible) {
      particles.push_back(pjv);
      continue;
    }
    const int rig_index = planner_to_rig[std::size_t(plan.particle_of_target[t])];
    const Vector2d start(setup_.sample.particles[std::size_t(rig_index)].x_m,
                         setup_.sample.particles[std::size_t(rig_index)].y_m);
    const Vector2d final_m = ps[std::size_t(rig_index)].center_m;
    const double err = (final_m - setup_.targets_m[t]).norm();
    result.final_error_m.push_back(err);
    result.max_error_m = std::max(result.max_error_m, err);
    sum2 += err * err;
    pjv["particle"] = rig_index;
    pjv["start_m"] = vec(start);
    pjv["final_m"] = vec(final_m);
    pjv["error_m"] = err;
    json::Array legs;
    for (const LegResult& lr : result.legs) {
      if (lr.particle != rig_index) continue;
      json::Value lj;
      lj["leg"] = lr.leg;
      lj["failed"] = lr.failed;
      if (lr.failed) lj["why"] = lr.task.failure;
      lj["contact_found"] = lr.task.contact_found;
      lj["stopped_on_saturation"] = lr.task.stopped_on_saturation;
      lj["hxy_sheared"] = lr.task.hxy_sheared;
      lj["stopped_at_end_point"] = lr.task.stopped_at_end_point;
      lj["push_travel_m"] = lr.task.push_travel_m;
      lj["estimated_displacement_m"] = lr.task.estimated_displacement_m;
      lj["peak_deflection_V"] = lr.task.peak_deflection_V;
      lj["true_m"] = vec(lr.true_m);
      lj["predicted_model_m"] = vec(lr.predicted_model_m);
      lj["predicted_hxy_m"] = vec(lr.predicted_hxy_m);
      lj["model_prediction_error_m"] = (lr.predicted_model_m - lr.true_m).norm();
      lj["hxy_prediction_error_m"] = (lr.predicted_hxy_m - lr.true_m).norm();
      if (lr.detected) {
        lj["detected_m"] = vec(lr.detected_m);
        lj["detection_error_m"] = (lr.detected_m - lr.true_m).norm();
        lj["model_vs_image_m"] = (lr.predicted_model_m - lr.detected_m).norm();
        lj["hxy_vs_image_m"] = (lr.predicted_hxy_m - lr.detected_m).norm();
      }
      lj["simulated_s"] = lr.simulated_s;
      legs.push_back(lj);
    }
    pjv["legs"] = legs;
    particles.push_back(pjv);
  }
  result.rms_error_m = result.final_error_m.empty() ? 0.0 : std::sqrt(sum2 / double(result.final_error_m.size()));
  rep["particles"] = particles;
  rep["max_error_m"] = result.max_error_m;
  rep["rms_error_m"] = result.rms_error_m;
  rep["control"] = setup_.control == tasks::PushControl::hxy ? "hxy" : "open";
  rep["method"] = vision::detect_method_name(setup_.method);
  rep["calibrated"] = setup_.calibrate;
  rep["simulated_s"] = stage_->read().time_s;
  rep["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  if (pictures) {
    // Where each pushed particle was seen after its last leg.
    std::vector<Vector2d> seen;
    for (std::size_t k = 0; k < result.legs.size(); ++k) {
      const LegResult& lr = result.legs[k];
      const bool last = k + 1 == result.legs.size() || result.legs[k + 1].particle != lr.particle;
      if (last && lr.detected) seen.push_back(setup_.camera.pixel_of(lr.detected_m, view.tip_over_sample_m));
    }
    const double rp = settings_.park_height_m / frame_.scale_m_per_px;
    save(picture_final(frame(), targets_px, seen, rp, tip_px_, region), "om-final.png");
    save(vision::crop_image(frozen, region.x0, region.y0, region.width, region.height), "om-start.png");
    std::vector<ScanObservation> scan;
    for (const auto& ob : impl_->scan_obs) scan.push_back({ob.stage_m, ob.pixel});
    plot_calibration(setup_.images_dir + "/calibration.png", scan, vision::calibrate_om_frame(impl_->scan_obs).frame,
                     impl_->tilt_s, impl_->tilt_z);
    impl_->pictures.push_back("calibration.png");
    if (!impl_->trace_t.empty()) {
      plot_push_trace(setup_.images_dir + "/push-deflection.png", impl_->trace_t, impl_->trace_V, impl_->trace_model_V,
                      trace_touch_s);
      impl_->pictures.push_back("push-deflection.png");
    }
    json::Array names;
    for (const auto& n : impl_->pictures) names.push_back(n);
    rep["images"] = names;
  }
  publish("done", -1, nullptr, true);
  return result;
}

// ------------------------------------------------ targets
std::vector<Vector2d> targets_from_json(const json::Value& doc, const std::string& origin) {
  auto point = [&](const json::Value& v, const std::string& key) {
    if (!v.is_array() || v.as_array().size() != 2 || !v.as_array()[0].is_number() || !v.as_array()[1].is_number())
      throw InputError(origin + ": " + key + ": each point must be [x_m, y_m]");
    const Vector2d p(v.as_array()[0].as_number(), v.as_array()[1].as_number());
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e-2) throw InputError(origin + ": " + key + ": point out of range");
    return p;
  };
  auto points = [&](const std::string& key) {
    const json::Value* v = doc.find(key);
    if (!v || !v->is_array() || v->as_array().empty()) throw InputError(origin + ": " + key + " must be a list of [x_m, y_m]");
    std::vector<Vector2d> out;
    for (const auto& p : v->as_array()) out.push_back(point(p, key));
    return out;
  };
  auto count = [&]() {
    const json::Value* c = doc.find("count");
    if (!c || !c->is_number() || c->as_number() < 1 || c->as_number() > 100 || c->as_number() != std::floor(c->as_number()))
      throw InputError(origin + ": count must be an integer in [1, 100]");
    return int(c->as_number());
  };
  if (!doc.is_object()) throw InputError(origin + ": expected a JSON object");
  for (const auto& [key, value] : doc.as_object())
    if (key != "targets_m" && key != "line_m" && key != "polyline_m" && key != "count" && key != "comment")
      throw InputError(origin + ": unknown key '" + key + "' (targets_m, line_m, polyline_m, count)");
  const int given = int(doc.find("targets_m") != nullptr) + int(doc.find("line_m") != nullptr) +
                    int(doc.find("polyline_m") != nullptr);
  if (given != 1) throw InputError(origin + ": give exactly one of targets_m, line_m, polyline_m");
  if (doc.find("targets_m")) return points("targets_m");
  if (doc.find("line_m")) {
    const auto v = points("line_m");
    if (v.size() != 2) throw InputError(origin + ": line_m must have exactly 2 points");
    return tasks::targets_on_polyline(v, count());
  }
  return tasks::targets_on_polyline(points("polyline_m"), count());
}

std::vector<Vector2d> read_targets(const std::string& path) {
  json::Value doc;
  try {
    doc = json::parse_file(path, 1u << 20, "targets file");  // a few points; a megabyte is not a target list
  } catch (const InputError& e) {
    throw FileError(path, e.what());
  }
  return targets_from_json(doc, path);
}

}  // namespace telenano::tasks
