#include "app/training/operator_model.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::training {

namespace {
constexpr double kMaxHandForce_N = 18;      // the force sensor's range (Sec. 5.1.1)
constexpr double kWanderTime_s = 0.1;       // correlation time of the perception errors
constexpr double kTremorTime_s = 0.05;      // correlation time of the motor noise
constexpr double kArmSpeedCutoff_Hz = 10;   // proprioceptive speed estimate

// One step of an Ornstein-Uhlenbeck process of unit variance.
double ou_step(double state, double dt, double tau, core::SeededRandom& rng) {
  const double a = std::exp(-dt / tau);
  return a * state + std::sqrt(1 - a * a) * rng.gaussian();
}
}  // namespace

OperatorProfile operator_profile(const std::string& name) {
  OperatorProfile p;
  p.name = name;
  if (name == "expert") {
    // Reaction time of a practised, attentive operator to a haptic cue
    // (~150 ms), hand-force bandwidth of fine force control (4 Hz), force
    // JND ~7 % (Jones 1989), slows down near the surface.
    return p;
  }
  if (name == "novice") {
    p.reaction_delay_s = 0.28;        // slower to react
    p.bandwidth_Hz = 2.0;             // coarser hand
    p.motor_noise_fraction = 0.08;
    p.motor_noise_floor_N = 0.03;
    p.force_perception_fraction = 0.15;  // an untrained sense of the force
    p.force_perception_floor_N = 0.05;
    p.visual_noise_m = 1.5e-9;
    p.correction_time_s = 0.12;       // corrects hard and fast: overshoots against its delay
    p.cruise_speed_fraction = 0.6;    // moves faster ...
    p.caution_time_s = 0;             // ... and does not slow down before the surface
    p.contact_threshold_fraction = 0.5;
    p.stop_margin_fraction = -0.2;    // stops only once past the target
    return p;
  }
  throw InputError("unknown operator model 'builtin:" + name + "' (expected builtin:expert|builtin:novice or a CSV file)");
}

HumanOperatorModel::HumanOperatorModel(const OperatorProfile& profile, const TaskGoal& goal, std::uint64_t seed)
    : p_(profile), g_(goal), rng_(seed) {
  if (!(g_.alpha_p > 0 && g_.alpha_f > 0)) throw InputError("operator model: the scaling must be positive");
  if (g_.kind == ExerciseKind::follow) phase_ = Phase::press;  // the tip starts in contact
}

double HumanOperatorModel::force_N(double, double, double) noexcept { return hand_N_; }

Percept HumanOperatorModel::delayed(double dt) noexcept {
  const int lag = std::clamp(int(std::lround(p_.reaction_delay_s / std::max(dt, 1e-6))), 0, kDelayCapacity - 1);
  const int back = std::min(lag, filled_ - 1);
  return line_[(head_ - 1 - back + kDelayCapacity) % kDelayCapacity];
}

void HumanOperatorModel::speed_goal(double slave_speed, const Percept&, double dt) noexcept {
  const double arm_goal = slave_speed / (g_.alpha_p * g_.position_ratio);
  command_N_ += g_.felt_damping_N_s_per_m * (arm_goal - arm_v_) * dt / p_.correction_time_s;
}

void HumanOperatorModel::force_goal(double felt_goal_N, const Percept& p, double dt) noexcept {
  command_N_ += (felt_goal_N - p.felt_force_N) * dt / p_.correction_time_s;
}

void HumanOperatorModel::next_region() noexcept {
  wants_next_ = false;
  ++region_;
  phase_ = Phase::approach;
  phase_t_ = 0;
  min_felt_ = 0;
}

void HumanOperatorModel::start_leg() noexcept {
  phase_ = Phase::approach;
  phase_t_ = 0;
  command_N_ = hand_N_ = 0;
  filled_ = 0;
  have_last_ = false;
}

const char* HumanOperatorModel::phase_name() const noexcept {
  switch (phase_) {
    case Phase::approach: return "approach";
    case Phase::press: return "press";
    case Phase::settle_low: return "probe (low)";
    case Phase::settle_high: return "probe (high)";
    case Phase::hold: return "hold";
    case Phase::retract: return "retract";
    case Phase::done: return "done";
  }
  return "";
}

void HumanOperatorModel::observe(const Percept& now, double dt) noexcept {
  if (!(dt > 0)) return;
  line_[head_] = now;
  head_ = (head_ + 1) % kDelayCapacity;
  filled_ = std::min(filled_ + 1, kDelayCapacity);
  Percept d = delayed(dt);

  // Perception: noisy felt force and display, speed from the delayed position.
  wander_ = ou_step(wander_, dt, kWanderTime_s, rng_);
  d.felt_force_N += (p_.force_perception_fraction * std::abs(d.felt_force_N) + p_.force_perception_floor_N) * wander_;
  const double visual = p_.visual_noise_m * rng_.fast_gaussian();
  d.gap_m += visual, d.depth_m += visual, d.remaining_m += visual;
  if (have_last_) {
    const double raw = (d.arm_x_m - last_x_) / dt;
    const double a = dt / (dt + 1.0 / (2 * 3.141592653589793 * kArmSpeedCutoff_Hz));
    arm_v_ += a * (raw - arm_v_);
  }
  last_x_ = d.arm_x_m, have_last_ = true;
  phase_t_ += dt;

  // Decision: the phase machine of the exercise.
  const double felt_goal = g_.alpha_f * g_.target_force_N;
  const double cruise = p_.cruise_speed_fraction * g_.reference_speed_m_per_s;
  const double touch_felt = std::max(p_.contact_threshold_fraction * felt_goal, 3 * p_.force_perception_floor_N);
  const bool felt_contact = d.contact || d.felt_force_N > touch_felt;
  auto careful = [&](double distance_m, double min_fraction) {
    // Toward a goal `distance_m` ahead: slow down within the caution time
    // (the expert), or cruise (the novice).
    if (p_.caution_time_s <= 0) return distance_m > 0 ? cruise : -cruise;
    return std::clamp(distance_m / p_.caution_time_s, -cruise, cruise) +
           (distance_m > 0 ? min_fraction * cruise : 0.0);
  };
  auto enter = [&](Phase next) { phase_ = next, phase_t_ = 0; };
  switch (g_.kind) {
    case ExerciseKind::approach:
      speed_goal(careful(d.gap_m - g_.target_gap_m, 0.0), d, dt);
      break;
    case ExerciseKind::touch:
    case ExerciseKind::indent:
    case ExerciseKind::follow:
      if (phase_ == Phase::approach) {
        speed_goal(careful(d.gap_m, 0.15), d, dt);
        if (felt_contact) enter(Phase::press);
      } else if (phase_ == Phase::press) {
        if (g_.kind == ExerciseKind::indent) {
          const double error = g_.target_depth_m - d.depth_m;
          const double tau = p_.caution_time_s > 0 ? p_.caution_time_s : p_.correction_time_s;
          speed_goal(std::clamp(error / tau, -cruise, cruise), d, dt);
        } else {
          force_goal(felt_goal, d, dt);
        }
        if (d.goal_reached && g_.kind != ExerciseKind::follow) enter(Phase::retract);
      } else if (phase_ == Phase::retract) {
        speed_goal(-cruise, d, dt);
        if (!d.contact && d.gap_m > 5e-9) enter(Phase::done);
      } else {
        force_goal(0, d, dt);
      }
      break;
    case ExerciseKind::discriminate:
      if (phase_ == Phase::approach) {
        speed_goal(careful(d.gap_m, 0.15), d, dt);
        if (felt_contact) enter(Phase::settle_low);
      } else if (phase_ == Phase::settle_low) {
        // Press lightly, wait, note where the arm is ...
        force_goal(0.5 * felt_goal, d, dt);
        if (phase_t_ > 1.0) x_low_ = d.arm_x_m, f_low_ = d.felt_force_N, enter(Phase::settle_high);
      } else if (phase_ == Phase::settle_high) {
        // ... press harder, wait: the arm's give is the region's compliance.
        force_goal(felt_goal, d, dt);
        if (phase_t_ > 1.0) {
          const double dx = d.arm_x_m - x_low_;
          const double stiffness = dx > 0 ? (d.felt_force_N - f_low_) / dx : 1e300;
          if (!g_.judge_stickiest && (answer_ < 0 || stiffness < best_)) best_ = stiffness, answer_ = region_;
          retract_from_x_ = d.arm_x_m;
          enter(Phase::retract);
        }
      } else if (phase_ == Phase::retract) {
        speed_goal(-cruise, d, dt);
        min_felt_ = std::min(min_felt_, d.felt_force_N);  // the pull-off felt on the way out
        if (!d.contact && d.gap_m > 20e-9) {
          if (g_.judge_stickiest && (answer_ < 0 || -min_felt_ > best_)) best_ = -min_felt_, answer_ = region_;
          if (region_ + 1 < g_.regions) {
            wants_next_ = true;
          }
          enter(region_ + 1 < g_.regions ? Phase::hold : Phase::done);
        }
      } else {
        speed_goal(0, d, dt);  // waiting for the next region, or finished
      }
      break;
    case ExerciseKind::push:
    case ExerciseKind::assemble:
      if (phase_ == Phase::approach) {
        speed_goal(cruise, d, dt);
        if (felt_contact) enter(Phase::press);
      } else if (phase_ == Phase::press) {
        const double stop_at = p_.stop_margin_fraction * g_.tolerance_m;
        speed_goal(careful(d.remaining_m - stop_at, 0.1), d, dt);
        if (d.remaining_m <= stop_at) retract_from_x_ = d.arm_x_m, enter(Phase::retract);
      } else if (phase_ == Phase::retract) {
        speed_goal(-cruise, d, dt);
        if (d.arm_x_m < retract_from_x_ - 0.1e-6 / g_.alpha_p && !d.contact) enter(Phase::done);
      } else {
        speed_goal(0, d, dt);
      }
      break;
  }

  // Action: the hand force through the neuromuscular lag, with motor noise.
  command_N_ = std::clamp(command_N_, -kMaxHandForce_N, kMaxHandForce_N);
  tremor_ = ou_step(tremor_, dt, kTremorTime_s, rng_);
  const double noisy = command_N_ + (p_.motor_noise_fraction * std::abs(command_N_) + p_.motor_noise_floor_N) * tremor_;
  const double a = dt / (dt + 1.0 / (2 * 3.141592653589793 * p_.bandwidth_Hz));
  hand_N_ = std::clamp(hand_N_ + a * (noisy - hand_N_), -kMaxHandForce_N, kMaxHandForce_N);
}

}  // namespace telenano::training
