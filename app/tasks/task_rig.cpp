#include "app/tasks/task_rig.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/core/error.hpp"
#include "physics/params/dynamics_params.hpp"

namespace telenano::tasks {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

physics::ProbeSimulatorOptions probe_options(const VirtualRigConfig& c, double surface0_m) {
  physics::ProbeSimulatorOptions o;
  o.model = c.params.interaction.contact_model;
  o.stepping = physics::CantileverStepping::quasi_static;
  o.initial_gap_m = c.start_height_m + surface0_m;  // base gap = initial - x_s - s
  o.seed = c.seed;
  return o;
}

double plane_at(const core::Plane& p, const Vector2d& q) { return p.a + p.bx * q.x() + p.by * q.y(); }

}  // namespace

VirtualTaskRig::VirtualTaskRig(const VirtualRigConfig& config)
    : config_(config),
      probe_(config.params, probe_options(config, plane_at(config.substrate, config.tip_over_sample_m))),
      xy_stage_(physics::piezo_stage_config(config.params, config.seed ^ 0x9e3779b97f4a7c15ULL)),
      particles_(config.particles),
      electronics_(physics::deflection_electronics(config.params)),
      noise_(config.seed ^ 0xdeadbeefULL) {
  if (!(config.start_height_m > 0)) throw InputError("task rig: the tip must start above the substrate");
  for (const auto& p : particles_)
    if (!(p.radius_m > 0) || !p.center_m.allFinite()) throw InputError("task rig: a particle has no valid radius");
  // One pushing model per distinct radius.
  std::vector<double> radii;
  for (const auto& p : particles_) {
    int found = -1;
    for (std::size_t k = 0; k < radii.size(); ++k)
      if (std::abs(radii[k] - p.radius_m) <= 1e-12 * p.radius_m) found = int(k);
    if (found < 0) {
      physics::Params params = config.params;
      params.particle.radius_m = p.radius_m;
      models_.push_back(std::make_unique<physics::PushModel>(physics::make_push_model(params, config.push_options)));
      const physics::PushState s = physics::initial_push_state(*models_.back());
      contact_distance_m_.push_back(s.tip_rest_m.x() - s.particle_m.x());
      radii.push_back(p.radius_m);
      found = int(radii.size()) - 1;
    }
    model_of_particle_.push_back(found);
  }
  const Vector2d q0 = config.tip_over_sample_m;
  apex_m_ = plane_at(config.substrate, q0) + config.start_height_m;
  const double surface0 = surface_under_tip_m(q0);
  probe_.reset(0.0, 50e-6, 50e-6, surface0);
  apex_m_ = surface0 + probe_.truth().gap_m;
  xy_stage_.reset(Vector3d(config.stage_center_m.x(), config.stage_center_m.y(), 0.0));
  reading_.stage_m = Vector3d(config.stage_center_m.x(), config.stage_center_m.y(), 0.0);
}

double VirtualTaskRig::scale_m_per_V() const noexcept { return config_.params.electronics.sensitivity_m_per_V; }
double VirtualTaskRig::saturation_V() const noexcept { return electronics_.saturation_V; }
double VirtualTaskRig::noise_pp_V() const noexcept { return config_.params.electronics.noise_pp_V; }

Vector3d VirtualTaskRig::stage_true_m() const noexcept {
  const Vector3d xy = xy_stage_.position_m();
  return Vector3d(xy.x(), xy.y(), probe_.truth().stage_position_m);
}

Vector2d VirtualTaskRig::sample_under_tip(const VirtualRigConfig& c, const Vector2d& stage_xy) noexcept {
  return c.tip_over_sample_m - (stage_xy - c.stage_center_m);
}

Vector2d VirtualTaskRig::sample_under_tip(const Vector2d& stage_xy) const noexcept {
  return sample_under_tip(config_, stage_xy);
}

Vector2d VirtualTaskRig::tip_over_sample_m() const noexcept {
  const Vector3d xy = xy_stage_.position_m();
  return sample_under_tip(Vector2d(xy.x(), xy.y()));
}

double VirtualTaskRig::tip_height_m() const noexcept { return probe_.truth().gap_m; }

double VirtualTaskRig::tip_above_substrate_m() const noexcept {
  return apex_m_ - plane_at(config_.substrate, tip_over_sample_m());
}

double VirtualTaskRig::substrate_height_m(const Vector2d& q) const noexcept { return plane_at(config_.substrate, q); }

std::vector<core::ParticleState> VirtualTaskRig::particle_states() const {
  std::vector<core::ParticleState> out;
  int id = 0;
  for (const auto& p : particles_) {
    core::ParticleState s;
    s.center_m = Eigen::Vector3d(p.center_m.x(), p.center_m.y(), substrate_height_m(p.center_m) + p.radius_m);
    s.radius_m = p.radius_m;
    s.id = id++;
    out.push_back(s);
  }
  return out;
}

const physics::PushModel& VirtualTaskRig::push_model(int particle) const {
  if (particle < 0 || std::size_t(particle) >= particles_.size()) throw InputError("task rig: no such particle");
  return *models_[std::size_t(model_of_particle_[std::size_t(particle)])];
}

// The substrate, or a particle's cap where the tip comes down on one from
// above (apex above the particle's top); beside a particle, below its top,
// the tip meets it through the pushing model instead.
double VirtualTaskRig::surface_under_tip_m(const Vector2d& q) const noexcept {
  const double base = plane_at(config_.substrate, q);
  double z = base;
  for (std::size_t j = 0; j < particles_.size(); ++j) {
    const RigParticle& p = particles_[j];
    if (int(j) == contact_.particle) continue;
    const double d2 = (q - p.center_m).squaredNorm(), r2 = p.radius_m * p.radius_m;
    if (d2 >= r2 || apex_m_ - base < 2 * p.radius_m) continue;
    z = std::max(z, plane_at(config_.substrate, p.center_m) + p.radius_m + std::sqrt(r2 - d2));
  }
  return z;
}

void VirtualTaskRig::step(double dt_s, const Vector3d& ref) noexcept {
  if (!(dt_s > 0) || !ref.allFinite()) return;
  const Vector3d before = xy_stage_.position_m();
  xy_stage_.step(dt_s, Vector3d(ref.x(), ref.y(), 0.0));
  const Vector3d after = xy_stage_.position_m();
  const Vector2d q = sample_under_tip(Vector2d(after.x(), after.y()));
  const double surface = surface_under_tip_m(q);
  probe_.step(dt_s, ref.z(), 50e-6, 50e-6, surface);
  apex_m_ = surface + probe_.truth().gap_m;
  time_s_ += dt_s;
  update_contact(dt_s, Vector2d(after.x() - before.x(), after.y() - before.y()));

  // The measured deflection: the substrate contact's plus the push's zeta_z.
  const double push_zeta = contact_.particle >= 0 ? contact_.sample.zeta_z_m : 0.0;
  const double pp = noise_pp_V();
  const double noise = pp > 0 ? pp * (noise_.uniform() - 0.5) : 0.0;
  const physics::DeflectionReading r =
      physics::read_deflection(electronics_, probe_.truth().deflection_m + push_zeta, noise);
  reading_.time_s = time_s_;
  const Vector3d m = xy_stage_.measured_m();
  reading_.stage_m = Vector3d(m.x(), m.y(), probe_.reading().stage_measured_m);
  reading_.deflection_V = r.output_V;
  reading_.saturated = r.saturated;
}

void VirtualTaskRig::update_contact(double dt_s, const Vector2d& stage_delta) noexcept {
  const Vector3d xyz = xy_stage_.position_m();
  const Vector2d stage(xyz.x(), xyz.y());
  const Vector2d q_tip = sample_under_tip(stage);
  const double h = apex_m_ - plane_at(config_.substrate, q_tip);  // above the substrate
  // The stage velocity, smoothed over ~20 ms: the closed loop follows its
  // LVDT, so one tick's motion is mostly sensor noise at push speeds.
  constexpr double kVelocityTau_s = 0.02;
  const double w = std::min(1.0, dt_s / kVelocityTau_s);
  velocity_ = (1 - w) * velocity_ + w * (stage_delta / dt_s);

  if (contact_.particle < 0) {
    const double speed = velocity_.norm();
    if (!(speed > 1e-9)) return;
    const Vector2d d = -velocity_ / speed;  // the tip's motion over the sample
    for (std::size_t j = 0; j < particles_.size(); ++j) {
      const RigParticle& p = particles_[j];
      if (!(h < 2 * p.radius_m)) continue;  // passes over it
      const Vector2d r = p.center_m - q_tip;
      const double cd = contact_distance_m_[std::size_t(model_of_particle_[j])];
      // Not there, or moving apart (this step's motion, and the smoothed
      // direction too: sensor noise in one step must not start a "push"
      // of a particle the tip is backing away from).
      if (r.norm() > cd || !(r.dot(stage_delta) < 0) || !(r.dot(d) > 0)) continue;
      // Contact: the model starts at zero load; the overlap this step made
      // is handed to it as travel already done.
      contact_ = RigContact{};
      contact_.particle = int(j);
      contact_.direction = d;
      const double overlap = std::max(0.0, cd - r.norm());
      contact_.stage_at_contact_m = stage + overlap * d;  // stage travel is along -d
      contact_.push_direction_rad =
          physics::push_direction_rad(d, config_.cantilever_angle_deg * std::numbers::pi / 180.0);
      push_state_ =
          physics::initial_push_state(*models_[std::size_t(model_of_particle_[j])], contact_.push_direction_rad);
      last_pushed_m_ = max_travel_m_ = 0;
      anchor_particle_ = p.center_m;
      anchor_tip_ = q_tip - overlap * d;
      anchor_pushed_ = 0;
      break;
    }
    if (contact_.particle < 0) return;
  }

  RigParticle& p = particles_[std::size_t(contact_.particle)];
  const physics::PushModel& model = *models_[std::size_t(model_of_particle_[std::size_t(contact_.particle)])];
  const Vector2d d = contact_.direction;
  const double travel = (stage - contact_.stage_at_contact_m).dot(-d);
  const double velocity = (travel - push_state_.stage_m) / dt_s;
  physics::step_push(model, push_state_, dt_s, velocity);
  contact_.sample = physics::observe(model, push_state_);
  contact_.travel_m = travel;
  const double pushed = contact_.sample.pushed_m;
  const double dp = pushed - last_pushed_m_;
  last_pushed_m_ = pushed;

  // In the plane. Sticking to the tip (push inside the friction cone around
  // the contact normal): the particle keeps its place beside the tip's path
  // and moves along it by what the model pushed since the last anchor.
  // Sliding: along the cone's edge, and the anchor moves along.
  Vector2d n = p.center_m - q_tip;
  const double nn = n.norm();
  n = nn > 0 ? Vector2d(n / nn) : d;
  const Vector2d chord = q_tip - anchor_tip_;
  constexpr double kChord_m = 30e-9;
  const Vector2d path = chord.norm() > kChord_m ? Vector2d(chord.normalized()) : d;
  const double cos_a = std::clamp(n.dot(path), -1.0, 1.0);
  const double a = std::acos(cos_a);
  const double phi_s = std::atan(model.tip.mu_static), phi_k = std::atan(model.tip.mu_kinetic);
  if (a <= phi_s) {
    p.center_m = anchor_particle_ + (pushed - anchor_pushed_) * path;
    contact_.sliding_on_tip = false;
  } else {
    const double side = (n.x() * path.y() - n.y() * path.x()) >= 0 ? 1.0 : -1.0;  // rotate n toward the path
    const double c = std::cos(side * phi_k), s = std::sin(side * phi_k);
    const Vector2d u(c * n.x() - s * n.y(), s * n.x() + c * n.y());
    p.center_m += dp * cos_a / std::cos(phi_k) * u;
    contact_.sliding_on_tip = true;
    anchor_particle_ = p.center_m;
    anchor_tip_ = q_tip;
    anchor_pushed_ = pushed;
  }
  max_travel_m_ = std::max(max_travel_m_, travel);

  // Release: tip above the particle, stage backing off, or slid off the tip.
  const Vector2d r = p.center_m - q_tip;
  const double lateral = (r - r.dot(d) * d).norm();
  const double cd = contact_distance_m_[std::size_t(model_of_particle_[std::size_t(contact_.particle)])];
  constexpr double kBackOff_m = 20e-9;
  if (!(h < 2 * p.radius_m) || travel < max_travel_m_ - kBackOff_m || lateral > cd) {
    contact_ = RigContact{};
    last_pushed_m_ = max_travel_m_ = 0;
  }
}

core::HeightMap VirtualTaskRig::true_surface(const Vector2d& center, double size, int pixels) const {
  if (pixels < 8 || pixels > 4096 || !(size > 0)) throw InputError("task rig: AFM image size out of range");
  core::HeightMap m(pixels, pixels, size, size);
  m.xoff_m = center.x() - 0.5 * size;
  m.yoff_m = center.y() - 0.5 * size;
  m.title = "rig surface";
  for (int r = 0; r < pixels; ++r)
    for (int c = 0; c < pixels; ++c) m.at(c, r) = surface_under_tip_m(Vector2d(m.x_of_col(c), m.y_of_row(r)));
  return m;
}

core::HeightMap VirtualTaskRig::afm_image(const Vector2d& center, double size, int pixels,
                                             const physics::ScanOptions& options) const {
  const core::HeightMap surface = true_surface(center, size, pixels);
  // The substrate plane (absolute coordinates) speeds the dilation up.
  return physics::simulate_scan(surface, options, config_.substrate);
}

}  // namespace telenano::tasks
