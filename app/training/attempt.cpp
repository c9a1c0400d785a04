#include "app/training/attempt.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "app/edge/assets.hpp"
#include "app/training/exercise_slaves.hpp"
#include "app/training/motion_metrics.hpp"
#include "app/training/operator_model.hpp"
#include "app/training/scoring.hpp"
#include "haptics/control/controllers.hpp"
#include "haptics/devices/linear_motor.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/session/tactile_surface.hpp"
#include "haptics/session/teleoperator.hpp"
#include "physics/contact/contact.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/json.hpp"
#include "physics/params/params.hpp"

namespace telenano::training {

namespace {

using Eigen::Vector2d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTraceEvery = 10;         // one trace row per 10 ticks (100 Hz at 1 kHz)
constexpr double kStandoff_m = 150e-9;  // push: the tip starts this far behind the particle
constexpr double kAfterGoal_s = 3;      // the attempt ends at most this long after the goal
constexpr double kSlidingLost_m = 50e-9; // push: sliding this far along the tip loses the particle

// A master that adds the fixture's force to the motor command (torque mode).
class GuidedMaster final : public haptics::MasterDevice {
 public:
  explicit GuidedMaster(haptics::VirtualMasterDevice& inner) : inner_(inner) {}
  const haptics::MasterSpecs& specs() const override { return inner_.specs(); }
  haptics::MasterSample read() noexcept override { return inner_.read(); }
  void command_force(double f) noexcept override { inner_.command_force(f + fixture_N); }
  void command_position(double x) noexcept override { inner_.command_position(x); }
  void zero_output() noexcept override { inner_.zero_output(); }
  void advance(double t, double dt) noexcept override { inner_.advance(t, dt); }
  double motor_force_N() const noexcept override { return inner_.motor_force_N(); }
  double fixture_N = 0;

 private:
  haptics::VirtualMasterDevice& inner_;
};

physics::Params level_params(const ExerciseLevel& L, const std::string& extra = "") {
  std::string set = L.overrides;
  if (!extra.empty()) set += (set.empty() ? "" : ",") + extra;
  return physics::load_params(edge::preset_path(L.preset), set.empty() ? physics::ParamOverrides{}
                                                                         : physics::parse_overrides(set, "course level set"));
}

// The exercise's hidden regions (discriminate): the parameter override of each.
std::string region_override(const ExerciseLevel& L, std::size_t k) {
  if (L.judge == "softest") return "sample_youngs_modulus_Pa=" + json::format_number(L.region_moduli_Pa[k]);
  return "work_of_adhesion_J_per_m2=" + json::format_number(L.region_work_J_per_m2[k]);
}
std::size_t region_count(const ExerciseLevel& L) {
  return L.judge == "softest" ? L.region_moduli_Pa.size() : L.region_work_J_per_m2.size();
}
// The true answer: the softest (smallest modulus) or stickiest (largest work).
int true_answer(const ExerciseLevel& L) {
  const auto& v = L.judge == "softest" ? L.region_moduli_Pa : L.region_work_J_per_m2;
  const auto it = L.judge == "softest" ? std::min_element(v.begin(), v.end()) : std::max_element(v.begin(), v.end());
  return int(it - v.begin());
}

}  // namespace

namespace detail {

// The state of one attempt while it runs.
class Runner {
 public:
  Runner(const Course& course, const Exercise& exercise, const AttemptOptions& options, haptics::Operator* hand);
  // One tick; false once the attempt is over (the loop of run_attempt, a tick at a time).
  bool step();
  bool over() const { return over_; }
  double time_s() const { return double(i_) * dt_ + auto_time_s_; }
  const AttemptSample& latest() const { return latest_; }
  int damage_events() const { return int(a_.damage.size()) + (overloaded_ ? 1 : 0); }
  const ExerciseLevel& level() const { return L_; }
  void set_answer(int region) { opt_.answer = region; }
  Attempt finish();

 private:
  bool is_push() const { return ex_.kind == ExerciseKind::push || ex_.kind == ExerciseKind::assemble; }
  void build_normal_slave();
  std::unique_ptr<haptics::NanoSimulatorSlave> make_simulator(const physics::Params& params, double gap_m,
                                                              double preload_N, double x_m, double y_m);
  void build_push_slave();
  void build_operator();
  void start_teleoperation();
  void tick(std::uint64_t index);
  void check_damage(double t_s);
  void update_task(double t_s, const haptics::TeleopRecord& r);
  double fixture_force(const haptics::TeleopRecord& r) const;
  void finish_metrics();

  const Course& course_;
  const Exercise& ex_;
  const ExerciseLevel& L_;
  AttemptOptions opt_;
  haptics::Operator* hand_ = nullptr;  // the caller's hand (not owned), else the options' operator
  Attempt a_;
  double dt_ = 1e-3;
  std::uint64_t i_ = 0, max_ticks_ = 0;
  bool over_ = false;
  AttemptSample latest_;
  physics::Params params_;
  // The slave side (one of the two).
  std::unique_ptr<ReplaceableSlave> normal_;
  std::vector<std::unique_ptr<core::HeightMap>> surfaces_;  // tactile surfaces, kept alive
  std::unique_ptr<PushAxisSlave> push_;
  haptics::SlaveDevice* slave_ = nullptr;
  // Master, hand, controller, teleoperator.
  std::unique_ptr<HumanOperatorModel> model_;
  std::unique_ptr<haptics::ScriptedOperator> script_;
  std::unique_ptr<haptics::VirtualMasterDevice> device_;
  std::unique_ptr<GuidedMaster> master_;
  std::unique_ptr<haptics::ForceReflectingServoController> controller_;
  std::unique_ptr<haptics::Teleoperator> teleop_;
  haptics::LinearScaling scaling_;
  double position_ratio_ = 1;
  // Tip damage.
  std::unique_ptr<TipDamageModel> damage_;
  double mu_lateral_ = 0;
  bool overloaded_ = false;
  DamageEvent episode_;
  bool rebuild_tip_ = false;
  // Task progress.
  double auto_time_s_ = 0;     // automatic moves between pushes (assemble)
  double hold_s_ = 0, best_hold_s_ = 0, goal_t_s_ = kNaN;
  bool finished_ = false, touched_ = false, lost_ = false;
  double sliding_m_ = 0;
  Vector2d last_center_{0, 0};
  double err_sum2_ = 0, err_n_ = 0, in_window_n_ = 0, scan_n_ = 0, contact_n_ = 0;
  double position_error_m_ = kNaN;
  std::size_t region_ = 0, leg_ = 0;
  double region_started_s_ = 0;
  std::vector<double> leg_errors_m_;
  double depth_m_ = 0, gap_m_ = 0, remaining_m_ = 0;
  double scan_end_s_ = 0;
  double last_fixture_N_ = 0;
  double tip_limit_N_ = 0;     // the fresh tip's normal damage limit
  std::vector<double> arm_t_, arm_x_;
};

Runner::Runner(const Course& course, const Exercise& exercise, const AttemptOptions& options, haptics::Operator* hand)
    : course_(course), ex_(exercise), L_(level_of(exercise, options.level)), opt_(options), hand_(hand) {
  if (L_.link_delay_s > 0)
    throw InputError("exercise '" + ex_.id + "' level " + std::to_string(L_.level) + " asks for a link delay of " +
                     json::format_number(L_.link_delay_s) +
                     " s, but telenano has no network link yet (the delay hook waits for it)");
  if (!(opt_.rate_hz >= 100 && opt_.rate_hz <= 10000)) throw InputError("--rate-hz must be in [100, 10000]");
  if (!(opt_.guidance >= 0 && opt_.guidance <= 1)) throw InputError("guidance must be in [0, 1]");
  dt_ = 1.0 / opt_.rate_hz;
  max_ticks_ = static_cast<std::uint64_t>(std::ceil(L_.time_limit_s / dt_));
  a_.exercise = ex_.id;
  a_.level = L_.level;
  a_.seed = opt_.seed;
  a_.guidance = opt_.guidance;
  a_.operator_name = opt_.operator_spec;
  scaling_ = {L_.alpha_p, L_.alpha_f};
  params_ = level_params(L_, ex_.kind == ExerciseKind::discriminate ? region_override(L_, 0) : "");
  mu_lateral_ = ex_.kind == ExerciseKind::follow ? params_.pushing.friction_kinetic_tip_particle : 0.0;
  if (is_push())
    build_push_slave();
  else
    build_normal_slave();
  tip_limit_N_ = damage_->normal_limit_N();
  build_operator();
  haptics::ForceServoGains gains{10, 0, L_.K_f, true};
  position_ratio_ = gains.K_p / (1 + gains.K_p);
  controller_ = std::make_unique<haptics::ForceReflectingServoController>(gains, scaling_);
  start_teleoperation();
  if (ex_.kind == ExerciseKind::follow) {
    haptics::ScanPath path;
    path.enabled = true;
    path.x0_m = 1e-6, path.y0_m = 1e-6;
    path.vx_m_per_s = L_.scan_speed_m_per_s;
    path.t_start_s = 0.5;
    path.t_end_s = path.t_start_s + L_.scan_length_m / L_.scan_speed_m_per_s;
    scan_end_s_ = path.t_end_s;
    teleop_->set_scan_path(path);
  }
}

// A teleoperator from the present positions of both sides (their zero).
void Runner::start_teleoperation() {
  haptics::TeleopConfig config;
  config.safety.slave_force_limit_N =
      params_.electronics.saturation_V * params_.cantilever.stiffness_N_per_m * params_.electronics.sensitivity_m_per_V;
  controller_->reset(0.0);
  teleop_ = std::make_unique<haptics::Teleoperator>(*master_, *slave_, *controller_, config);
}

std::unique_ptr<haptics::NanoSimulatorSlave> Runner::make_simulator(const physics::Params& params, double gap_m,
                                                                    double preload_N, double x_m, double y_m) {
  haptics::NanoSimulatorOptions o;
  o.contact_model = params.interaction.contact_model;
  o.initial_gap_m = gap_m;
  o.seed = core::derive_seed(opt_.seed, 1 + a_.damage.size() + 10 * region_);
  o.preload_N = preload_N;
  o.x0_m = x_m, o.y0_m = y_m;
  if (ex_.kind == ExerciseKind::follow) {
    physics::SampleSpec spec = physics::default_spec(physics::SampleKind::grating);
    spec.xreal_m = L_.scan_length_m + 3e-6, spec.yreal_m = 2e-6;
    spec.xres = std::clamp(int(spec.xreal_m / 10e-9), 64, 4000), spec.yres = 8;
    spec.grating_pitch_m = L_.grating_pitch_m;
    spec.grating_step_m = L_.grating_step_m;
    surfaces_.push_back(std::make_unique<core::HeightMap>(
        haptics::reachable_surface(spec, params.tip.radius_m, params.tip.half_angle_deg)));
    o.surface = surfaces_.back().get();
  }
  return std::make_unique<haptics::NanoSimulatorSlave>(params, o);
}

void Runner::build_normal_slave() {
  const double preload = ex_.kind == ExerciseKind::follow ? L_.target_force_N : 0.0;
  normal_ = std::make_unique<ReplaceableSlave>(make_simulator(params_, L_.initial_gap_m, preload, 1e-6, 1e-6));
  slave_ = normal_.get();
  const physics::ContactInputs in = physics::contact_inputs(params_);
  damage_ = std::make_unique<TipDamageModel>(course_.tip, params_.tip.radius_m, in.reduced_modulus_Pa,
                                             params_.tip.poisson_ratio);
}

void Runner::build_push_slave() {
  tasks::VirtualRigConfig rig;
  rig.params = params_;
  rig.seed = opt_.seed;
  for (const ParticleGoal& p : L_.particles) rig.particles.push_back({Vector2d(p.x_m, p.y_m), params_.particle.radius_m});
  // The tip starts beside the first particle, behind it on the line to its target.
  const ParticleGoal& first = L_.particles.front();
  const Vector2d c(first.x_m, first.y_m), d = (Vector2d(first.target_x_m, first.target_y_m) - c).normalized();
  rig.tip_over_sample_m = c - d * (params_.particle.radius_m + params_.tip.radius_m + kStandoff_m);
  rig.start_height_m = 1.2e-6;
  const physics::PushModel model = physics::make_push_model(params_, rig.push_options);
  tasks::TaskSettings settings = tasks::task_settings_for(params_, model);
  push_ = std::make_unique<PushAxisSlave>(rig, settings);
  auto_time_s_ += push_->begin_leg(0, Vector2d(first.target_x_m, first.target_y_m), kStandoff_m, 0.0);
  slave_ = push_.get();
  const physics::PushModel& m = push_->rig().push_model(0);
  damage_ = std::make_unique<TipDamageModel>(course_.tip, m.reduced_radius_m, m.tip.reduced_modulus_Pa,
                                             params_.tip.poisson_ratio);
}

void Runner::build_operator() {
  const std::string prefix = "builtin:";
  haptics::Operator* hand = hand_;
  if (hand) {
    // the caller's hand (the app's master): no model, the criteria of a force script
  } else if (opt_.operator_spec.rfind(prefix, 0) == 0) {
    TaskGoal g;
    g.kind = ex_.kind;
    g.alpha_p = L_.alpha_p, g.alpha_f = L_.alpha_f;
    g.position_ratio = 10.0 / 11.0;  // FRS at its fixed point, K_p = 10
    g.felt_damping_N_s_per_m = haptics::LinearMotorParams{}.damping_N_s_per_m() / (1 + L_.K_f);
    g.reference_speed_m_per_s = is_push() ? params_.pushing.speed_m_per_s : L_.initial_gap_m / 1.5;
    g.target_gap_m = L_.target_gap_m, g.target_depth_m = L_.target_depth_m, g.tolerance_m = L_.tolerance_m;
    if (is_push()) g.tolerance_m = L_.target_radius_m;
    g.target_force_N = L_.target_force_N, g.force_tolerance_N = L_.force_tolerance_N;
    g.regions = int(region_count(L_));
    g.judge_stickiest = L_.judge == "stickiest";
    model_ = std::make_unique<HumanOperatorModel>(operator_profile(opt_.operator_spec.substr(prefix.size())), g,
                                                  core::derive_seed(opt_.seed, 99));
    hand = model_.get();
  } else {
    script_ = std::make_unique<haptics::ScriptedOperator>(haptics::read_operator_csv(opt_.operator_spec));
    hand = script_.get();
  }
  haptics::LinearMotorParams mp;
  mp.position_resolution_m = 40e-6;  // the real sensor step (Sec. 5.1.1)
  device_ = std::make_unique<haptics::VirtualMasterDevice>(mp, hand);
  master_ = std::make_unique<GuidedMaster>(*device_);
}

// The load on the tip's contact, its check, the overload episodes.
void Runner::check_damage(double t) {
  TipContactLoad load;
  if (is_push()) {
    const tasks::RigContact& c = push_->rig().contact();
    if (c.particle >= 0) load.hertz_load_N = c.sample.forces.tip_load_N, load.lateral_N = c.sample.forces.tip_friction_N;
  } else {
    const haptics::SlaveTruth truth = normal_->truth();
    if (truth.contact) {
      const physics::TipSampleLaw& law = normal_->inner().probe().law();
      double P = 0, k = 0;
      law.contact_load(law.contact_gap_m() - truth.gap_m, P, k);
      load.hertz_load_N = P - law.contact_model().pulloff_N();  // DMT: the adhesion loads the apex
      load.lateral_N = mu_lateral_ * load.hertz_load_N;
    }
  }
  const DamageCheck c = damage_->check(load);
  const double ratio = std::max(c.normal_ratio, c.lateral_ratio);
  if (c.damaging()) {
    if (!overloaded_) {
      overloaded_ = true;
      episode_ = DamageEvent{};
      episode_.t_s = t;
      episode_.kind = c.kind();
      episode_.radius_before_m = damage_->radius_m();
    }
    if (ratio > episode_.peak_ratio) {
      episode_.peak_ratio = ratio, episode_.load_N = load.hertz_load_N, episode_.lateral_N = load.lateral_N;
      episode_.kind = c.kind();
    }
  } else if (overloaded_) {
    overloaded_ = false;
    episode_.radius_after_m = damage_->blunt(episode_.peak_ratio);
    a_.damage.push_back(episode_);
    rebuild_tip_ = !is_push();
  }
}

double Runner::fixture_force(const haptics::TeleopRecord& r) const {
  const double g = opt_.guidance;
  if (!(g > 0)) return 0;
  const double k = L_.guidance_wall_stiffness_N_per_m, arm_per_slave = 1.0 / (L_.alpha_p * position_ratio_);
  switch (ex_.kind) {
    case ExerciseKind::approach:  // a soft wall at the target gap
      return -g * k * std::max(0.0, L_.target_gap_m - gap_m_) * arm_per_slave;
    case ExerciseKind::touch: {   // a soft wall where the force leaves the window's top
      const double excess = (r.slave_F_N - (L_.target_force_N + L_.force_tolerance_N)) / params_.cantilever.stiffness_N_per_m;
      return -g * k * std::max(0.0, excess) * arm_per_slave;
    }
    case ExerciseKind::indent:    // a soft wall above the target depth
      return -g * k * std::max(0.0, depth_m_ - L_.target_depth_m) * arm_per_slave;
    case ExerciseKind::push:
    case ExerciseKind::assemble:  // a guiding force along the planned path, toward the target
      return g * std::clamp(k * remaining_m_ * arm_per_slave, -L_.guidance_force_N, L_.guidance_force_N);
    default: return 0;
  }
}

// The exercise's criteria while it runs: holds, windows, regions, legs.
void Runner::update_task(double t, const haptics::TeleopRecord& r) {
  const haptics::SlaveTruth truth = slave_->truth();
  gap_m_ = truth.gap_m;
  const double F = truth.force_N;
  const bool goal_done = std::isfinite(goal_t_s_);
  auto hold = [&](bool inside) {
    hold_s_ = inside ? hold_s_ + dt_ : 0.0;
    best_hold_s_ = std::max(best_hold_s_, hold_s_);
    if (!goal_done && hold_s_ >= L_.hold_s) goal_t_s_ = t;
  };
  switch (ex_.kind) {
    case ExerciseKind::approach: {
      if (truth.contact) touched_ = true, finished_ = true;
      const double e = std::abs(gap_m_ - L_.target_gap_m);
      hold(!truth.contact && e <= L_.tolerance_m);
      position_error_m_ = e;
      if (goal_done) finished_ = true;
      break;
    }
    case ExerciseKind::touch: {
      // The steadiness of the hold: the rms force error over the hold that
      // reached the goal (the streak in the window), and the fraction of the
      // contact time before the goal spent in the window.
      const bool inside = truth.contact && std::abs(F - L_.target_force_N) <= L_.force_tolerance_N;
      if (truth.contact && !goal_done) {
        const double e = F - L_.target_force_N;
        contact_n_ += 1, in_window_n_ += inside;
        if (!inside) err_sum2_ = err_n_ = 0;
        else err_sum2_ += e * e, err_n_ += 1;
      }
      hold(inside);
      break;
    }
    case ExerciseKind::indent: {
      const double a0 = normal_->inner().probe().law().contact_gap_m();
      depth_m_ = truth.contact ? std::max(0.0, a0 - gap_m_) : 0.0;
      const double e = std::abs(depth_m_ - L_.target_depth_m);
      hold(truth.contact && e <= L_.tolerance_m);
      if (truth.contact && !goal_done) position_error_m_ = e;
      break;
    }
    case ExerciseKind::discriminate: {
      // Next region: when the operator asks (models) or its time slot is over
      // (force scripts), and only with the tip lifted off.
      const double slot = L_.time_limit_s / double(region_count(L_));
      const bool asked = model_ ? model_->wants_next() : t - region_started_s_ > slot;
      if (asked && !truth.contact && gap_m_ > 5e-9 && region_ + 1 < region_count(L_)) {
        ++region_;
        region_started_s_ = t;
        const physics::Params p = level_params(L_, region_override(L_, region_));
        physics::Params blunted = p;
        blunted.tip.radius_m = damage_->radius_m();
        normal_->replace(make_simulator(blunted, std::max(gap_m_, 1e-9), 0, truth.tip_x_m, truth.tip_y_m));
        // The tip's limits against this region's sample (its own E*).
        damage_ = std::make_unique<TipDamageModel>(course_.tip, blunted.tip.radius_m,
                                                   physics::contact_inputs(blunted).reduced_modulus_Pa,
                                                   blunted.tip.poisson_ratio);
        if (model_) model_->next_region();
      }
      if (model_ && model_->done()) finished_ = true, goal_t_s_ = t;
      break;
    }
    case ExerciseKind::follow:
      if (t >= 0.5 && t <= scan_end_s_) {
        const double e = F - L_.target_force_N;
        err_sum2_ += e * e, err_n_ += 1, scan_n_ += 1;
        in_window_n_ += std::abs(e) <= L_.force_tolerance_N;
      }
      if (t > scan_end_s_) finished_ = true, goal_t_s_ = t;
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble: {
      remaining_m_ = push_->remaining_m();
      const tasks::RigContact& c = push_->rig().contact();
      // The particle slides off the tip: it moves on along the tip's edge
      // (a touch at the reversal that slides a nanometre is not a loss).
      const auto& p = push_->rig().particles()[std::size_t(push_->particle())];
      sliding_m_ = c.particle >= 0 && c.sliding_on_tip ? sliding_m_ + (p.center_m - last_center_).norm() : 0.0;
      last_center_ = p.center_m;
      if (sliding_m_ > kSlidingLost_m) lost_ = true;
      // Off the planned line by more than the target circle: lost as well.
      const ParticleGoal& goal = L_.particles[leg_];
      const Vector2d start(goal.x_m, goal.y_m), end(goal.target_x_m, goal.target_y_m);
      const Vector2d u = (end - start).normalized(), off = p.center_m - start;
      if (std::abs(off.x() * u.y() - off.y() * u.x()) > L_.target_radius_m) lost_ = true;
      const bool leg_done = model_ ? model_->done() : false;
      if (leg_done) {
        leg_errors_m_.push_back(push_->distance_to_target_m());
        if (leg_ + 1 < L_.particles.size()) {
          ++leg_;
          const ParticleGoal& next = L_.particles[leg_];
          const double moved_s = push_->begin_leg(int(leg_), Vector2d(next.target_x_m, next.target_y_m), kStandoff_m, 0.0);
          auto_time_s_ += moved_s;
          // Re-indexing: while the stage moves, the hand lets go and the
          // arm's position loop brings it back to its centre; teleoperation
          // starts again from there (a new zero on both sides).
          model_->start_leg();
          remaining_m_ = push_->remaining_m();  // the new leg's, not the last one's (the operator reads it next tick)
          device_->command_position(0);
          for (double s = 0; s < moved_s; s += dt_) device_->advance(s, dt_);
          start_teleoperation();
        } else {
          finished_ = true, goal_t_s_ = t;
        }
      }
      break;
    }
  }
  // After the goal, the attempt ends once the operator has finished (lifted
  // off), or a few seconds later.
  if (goal_done && (t - goal_t_s_ > kAfterGoal_s || (model_ && model_->done()))) finished_ = true;
  (void)r;
}

void Runner::tick(std::uint64_t index) {
  haptics::TickContext ctx;
  ctx.index = index;
  ctx.t_s = double(index) * dt_;
  ctx.dt_s = dt_;
  ctx.period_s = dt_;
  master_->fixture_N = last_fixture_N_;
  teleop_->tick(ctx);
  const haptics::TeleopRecord r = teleop_->last_record();  // a copy: a new leg replaces the teleoperator
  const double t = ctx.t_s + auto_time_s_;
  check_damage(t);
  if (rebuild_tip_) {
    // The blunted tip for the rest of the attempt: a new simulator under the
    // same stage, pressing as the old one did.
    rebuild_tip_ = false;
    const haptics::SlaveTruth truth = normal_->truth();
    physics::Params p = ex_.kind == ExerciseKind::discriminate ? level_params(L_, region_override(L_, region_)) : params_;
    p.tip.radius_m = damage_->radius_m();
    const double limit = 0.9 * params_.electronics.saturation_V * params_.cantilever.stiffness_N_per_m *
                         params_.electronics.sensitivity_m_per_V;
    const bool pressing = truth.contact && truth.force_N > 1e-9;
    normal_->replace(make_simulator(p, pressing ? L_.initial_gap_m : std::max(truth.gap_m, 1e-9),
                                    pressing ? std::min(truth.force_N, limit) : 0.0, truth.tip_x_m, truth.tip_y_m));
  }
  update_task(t, r);
  const haptics::SlaveTruth truth = slave_->truth();
  a_.metrics.peak_force_N = std::max(a_.metrics.peak_force_N, std::abs(truth.force_N));
  last_fixture_N_ = fixture_force(r);
  arm_t_.push_back(t), arm_x_.push_back(device_->true_position_m());
  if (model_) {
    Percept p;
    p.t_s = t;
    p.felt_force_N = r.alpha_f_slave_F_N - last_fixture_N_;
    p.arm_x_m = r.master_x_m;
    p.gap_m = gap_m_, p.depth_m = depth_m_, p.remaining_m = remaining_m_;
    p.contact = truth.contact;
    p.goal_reached = std::isfinite(goal_t_s_);
    model_->observe(p, dt_);
  }
  {
    AttemptSample& s = latest_;
    s.t_s = t;
    s.master_x_m = r.master_x_m, s.hand_F_N = r.master_F_N, s.felt_F_N = r.alpha_f_slave_F_N, s.fixture_F_N = last_fixture_N_;
    s.slave_F_N = truth.force_N, s.gap_m = gap_m_, s.depth_m = depth_m_, s.remaining_m = remaining_m_;
    s.tip_radius_m = damage_->radius_m();
    s.region = int(region_);
    s.contact = truth.contact;
    if (index % kTraceEvery == 0) a_.trace.push_back(s);
  }
}

void Runner::finish_metrics() {
  AttemptMetrics& m = a_.metrics;
  const MotionMetrics motion = motion_metrics(arm_t_, arm_x_);
  m.path_length_m = motion.path_length_m;
  m.normalized_jerk = motion.normalized_jerk;
  m.tip_damage_events = int(a_.damage.size());
  m.position_error_m = position_error_m_;
  auto extra = [&](const char* key, double v) { m.extra.emplace_back(key, v); };
  extra("tip_limit_N", tip_limit_N_);
  switch (ex_.kind) {
    case ExerciseKind::approach:
      extra("hold_s", best_hold_s_);
      extra("final_gap_m", gap_m_);
      extra("touched", touched_ ? 1 : 0);
      break;
    case ExerciseKind::touch:
    case ExerciseKind::indent:
      extra("hold_s", best_hold_s_);
      if (ex_.kind == ExerciseKind::touch) {
        extra("force_rms_error_N", err_n_ > 0 ? std::sqrt(err_sum2_ / err_n_) : kNaN);
        extra("in_window_fraction", contact_n_ > 0 ? in_window_n_ / contact_n_ : 0);
      }
      break;
    case ExerciseKind::discriminate:
      extra("answer", model_ ? model_->answer() : opt_.answer);
      extra("correct", (model_ ? model_->answer() : opt_.answer) == true_answer(L_) ? 1 : 0);
      extra("regions_probed", double(region_ + 1));
      break;
    case ExerciseKind::follow:
      extra("force_rms_error_N", err_n_ > 0 ? std::sqrt(err_sum2_ / err_n_) : kNaN);
      extra("in_window_fraction", scan_n_ > 0 ? in_window_n_ / scan_n_ : 0);
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble: {
      // Legs not finished count where their particle is now.
      for (std::size_t k = leg_errors_m_.size(); k < L_.particles.size(); ++k) {
        const ParticleGoal& g = L_.particles[k];
        leg_errors_m_.push_back((push_->rig().particles()[k].center_m - Vector2d(g.target_x_m, g.target_y_m)).norm());
      }
      double worst = 0, in = 0;
      for (double e : leg_errors_m_) worst = std::max(worst, e), in += e <= L_.target_radius_m;
      m.position_error_m = worst;
      extra("particles_in_target", in);
      extra("lost", lost_ ? 1 : 0);
      break;
    }
  }
}

bool Runner::step() {
  if (over_) return false;
  if (i_ >= max_ticks_ || finished_) return !(over_ = true);
  tick(i_);
  // The time limit: the attempt ends on this tick (its index is the time).
  if (double(i_) * dt_ + auto_time_s_ >= L_.time_limit_s) return !(over_ = true);
  ++i_;
  over_ = finished_ || i_ >= max_ticks_;
  return !over_;
}

Attempt Runner::finish() {
  over_ = true;
  const std::uint64_t i = i_;
  if (overloaded_) {
    overloaded_ = false;
    episode_.radius_after_m = damage_->blunt(episode_.peak_ratio);
    a_.damage.push_back(episode_);
  }
  a_.metrics.time_s = std::min(L_.time_limit_s, double(i) * dt_ + auto_time_s_);
  a_.completed = std::isfinite(goal_t_s_);
  finish_metrics();
  judge_attempt(ex_, L_, a_, lost_, touched_);
  return a_;
}

}  // namespace detail

double AttemptMetrics::extra_value(const std::string& key, double fallback) const {
  for (const auto& [k, v] : extra)
    if (k == key) return v;
  return fallback;
}

Attempt run_attempt(const Course& course, const Exercise& exercise, const AttemptOptions& options) {
  detail::Runner runner(course, exercise, options, nullptr);
  while (runner.step()) {
  }
  return runner.finish();
}

AttemptRun::AttemptRun(const Course& course, const Exercise& exercise, const AttemptOptions& options,
                       haptics::Operator& hand)
    : runner_(std::make_unique<detail::Runner>(course, exercise, options, &hand)) {}
AttemptRun::~AttemptRun() = default;
bool AttemptRun::step() { return runner_->step(); }
bool AttemptRun::over() const { return runner_->over(); }
double AttemptRun::time_s() const { return runner_->time_s(); }
const AttemptSample& AttemptRun::latest() const { return runner_->latest(); }
int AttemptRun::damage_events() const { return runner_->damage_events(); }
const ExerciseLevel& AttemptRun::level() const { return runner_->level(); }
void AttemptRun::set_answer(int region) { runner_->set_answer(region); }
Attempt AttemptRun::finish() { return runner_->finish(); }

std::string attempt_trace_csv_header() {
  return "t_s,master_x_m,hand_F_N,felt_F_N,fixture_F_N,slave_F_N,gap_m,depth_m,remaining_m,tip_radius_m,region,contact";
}

void write_attempt_csv(const std::string& path, const Attempt& a) {
  core::OutputFile file(path);  // whole or not at all (docs/files.md)
  std::ostream& out = file.stream();
  out << attempt_trace_csv_header() << '\n';
  auto n = [](double x) { return json::format_number(x); };
  for (const AttemptSample& s : a.trace)
    out << n(s.t_s) << ',' << n(s.master_x_m) << ',' << n(s.hand_F_N) << ',' << n(s.felt_F_N) << ',' << n(s.fixture_F_N)
        << ',' << n(s.slave_F_N) << ',' << n(s.gap_m) << ',' << n(s.depth_m) << ',' << n(s.remaining_m) << ','
        << n(s.tip_radius_m) << ',' << s.region << ',' << (s.contact ? 1 : 0) << '\n';
  file.commit();
}

}  // namespace telenano::training
