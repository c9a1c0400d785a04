// Operator models for headless attempts and tests (issue 15): a person's hand
// on the virtual master, closed-loop on what the person feels and sees, not
// a force script. docs/training.md "Operator models" gives the figures.
//
// The loop (a crossover-model operator, McRuer & Jex 1967, with the hand of
// the force-control literature):
//   perception   the felt force (what the master renders against the hand),
//                the arm's position and speed (proprioception) and the
//                display (gap, indentation, the particle's distance to its
//                target, the contact light, the "goal reached" tone), all
//                seen `reaction_delay_s` late; the felt force with a Weber
//                fraction of noise (a slowly wandering error, 100 ms
//                correlation) plus a floor, the display with `visual_noise_m`;
//   decision     a phase machine per exercise kind (approach -> contact ->
//                regulate -> retract), the goal turned into a wanted arm
//                speed (position goals) or a wanted felt force (force goals)
//                through the operator's knowledge of the scaling;
//   action       an integral correction of the hand force toward the goal
//                with the time constant `correction_time_s` (force goals:
//                dF/dt = (F_goal - F_felt)/T_c; speed goals: dF/dt =
//                b_eff (v_goal - v_felt)/T_c with b_eff the arm's felt
//                damping), through the neuromuscular lag (`bandwidth_Hz`,
//                first order) and signal-dependent motor noise (Harris &
//                Wolpert 1998: sd = fraction |F| + floor), clipped at 18 N.
// A correction time short against the delay overshoots: the novice's.
// The expert slows down as the gap closes (`caution_time_s`); the novice
// cruises until it feels the contact, then reacts a reaction time late, so
// its hand keeps pushing (the arm stopped, it pushes harder) while the tip
// force rises: the classic crash.
#pragma once

#include <cstdint>
#include <string>

#include "app/training/course.hpp"
#include "haptics/devices/master_device.hpp"
#include "physics/core/seeded_random.hpp"

namespace telenano::training {

struct OperatorProfile {
  std::string name;
  double reaction_delay_s = 0.15;          // perception to action
  double bandwidth_Hz = 4;                 // neuromuscular lag of the hand force
  double motor_noise_fraction = 0.03;      // sd of the hand force / |F|
  double motor_noise_floor_N = 0.01;
  double force_perception_fraction = 0.07; // Weber fraction of the felt force
  double force_perception_floor_N = 0.02;
  double visual_noise_m = 0.5e-9;          // slave-side readout jitter as read
  double correction_time_s = 0.35;         // integral correction time constant
  double cruise_speed_fraction = 0.25;     // free-space slave speed, fraction of the level's reference speed
  double caution_time_s = 0.6;             // slows so as to reach the goal in ~this (0: no slowing)
  double contact_threshold_fraction = 0.3; // felt force taken as "contact", fraction of the goal force
  double stop_margin_fraction = 0.3;       // push: stops this fraction of the tolerance before the target
};

// "builtin:expert" | "builtin:novice" (the name after "builtin:");
// InputError otherwise.
OperatorProfile operator_profile(const std::string& name);

// What the instructions ask, in the numbers the operator works with.
struct TaskGoal {
  ExerciseKind kind = ExerciseKind::touch;
  double alpha_p = 1, alpha_f = 1;
  double position_ratio = 1;       // slave motion per alpha_p x_m (FRS: K_p/(1+K_p))
  double felt_damping_N_s_per_m = 200;  // b_m/(1 + K_f): the arm's resistance in free space
  double reference_speed_m_per_s = 1e-6; // slave speed scale of the level (cruise = fraction of it)
  double target_gap_m = 0, target_depth_m = 0, tolerance_m = 0;
  double target_force_N = 0, force_tolerance_N = 0;   // slave side
  int regions = 0;
  bool judge_stickiest = false;
};

// One instant of what the operator feels and sees (before the delay).
struct Percept {
  double t_s = 0;
  double felt_force_N = 0;     // master side
  double arm_x_m = 0;          // arm position from where the attempt started
  double gap_m = 1;            // tip above the surface (display)
  double depth_m = 0;          // indentation (display)
  double remaining_m = 0;      // particle to target along the path (display)
  bool contact = false;        // contact light
  bool goal_reached = false;   // the exercise's "done" tone
};

class HumanOperatorModel final : public haptics::Operator {
 public:
  HumanOperatorModel(const OperatorProfile& profile, const TaskGoal& goal, std::uint64_t seed);

  // The hand force on the arm (the device asks at each sub-step).
  double force_N(double t_s, double x_m, double v_m_per_s) noexcept override;
  // One tick of perception, decision and action (dt_s: the tick).
  void observe(const Percept& now, double dt_s) noexcept;

  // discriminate: the operator asks for the next region once it has probed
  // the present one and lifted the tip; the runner moves it and calls
  // next_region(); after the last one answer() is its judgement (0-based).
  bool wants_next() const noexcept { return wants_next_; }
  void next_region() noexcept;
  int answer() const noexcept { return answer_; }
  // push/assemble: finished with this leg (tip retracted); start_leg() for the next.
  bool done() const noexcept { return phase_ == Phase::done; }
  void start_leg() noexcept;
  const char* phase_name() const noexcept;
  const OperatorProfile& profile() const noexcept { return p_; }

 private:
  enum class Phase { approach, press, settle_low, settle_high, hold, retract, done };
  static constexpr int kDelayCapacity = 2048;  // ticks of delay line (>= 2 s at 1 kHz)
  Percept delayed(double dt_s) noexcept;
  void speed_goal(double slave_speed_m_per_s, const Percept& p, double dt_s) noexcept;
  void force_goal(double felt_N, const Percept& p, double dt_s) noexcept;

  OperatorProfile p_;
  TaskGoal g_;
  core::SeededRandom rng_;
  Percept line_[kDelayCapacity];
  int head_ = 0, filled_ = 0;
  double wander_ = 0, tremor_ = 0;    // perception error and motor noise processes (unit sd)
  double command_N_ = 0, hand_N_ = 0; // intended and applied hand force
  double arm_v_ = 0, last_x_ = 0;     // perceived arm speed
  bool have_last_ = false;
  Phase phase_ = Phase::approach;
  double phase_t_ = 0;
  // discriminate
  int region_ = 0, answer_ = -1;
  bool wants_next_ = false;
  double x_low_ = 0, f_low_ = 0, best_ = 0, min_felt_ = 0;
  double retract_from_x_ = 0;
};

}  // namespace telenano::training
