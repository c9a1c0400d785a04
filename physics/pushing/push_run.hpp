// Running a whole push (Sec. 7.5.4, 7.6.3): the histories of Figs. 7.13 and
// 7.14, the behaviour that emerged, and a planner's view of the outcome.
// Built on the steppable simulator (physics/pushing/push_simulator.hpp); this part
// allocates (the history), the simulator does not.
#pragma once

#include <optional>
#include <vector>

#include "physics/pushing/push_simulator.hpp"

namespace telenano::physics {

enum class PushBehaviour { sliding, stick_slip, rolling, stuck };
// "sliding", "stick-slip", "rolling", "stuck" (no shear: the push jammed).
const char* push_behaviour_name(PushBehaviour b);

struct PushRunOptions {
  double distance_m = 11e-6;     // stage travel (Sec. 7.6.3: 11 um)
  double speed_m_per_s = 0;      // 0: the model's V
  double sample_step_m = 0;      // stage travel between history rows; 0: distance / 4000
  bool record = true;            // keep the history
  std::optional<double> direction_rad;  // phi; unset: the model's (push_direction_deg)
};

// How the particle moved, from the simulated state (not from a trace):
// rolling when its rotation R_a |theta| accounts for more than half of its
// displacement on the substrate; stick-slip when the substrate contact went
// from sticking to slipping at least 3 more times after the shear point;
// stuck when it moved less than 10 % of the stage travel.
struct PushMotion {
  PushBehaviour behaviour = PushBehaviour::stuck;
  double pushed_m = 0;           // displacement on the substrate along the push
  double rolled_m = 0;           // R_a |theta|
  int substrate_restarts = 0;    // stick -> slip transitions after the first
  int tip_restarts = 0;
};
PushMotion classify_motion(const PushModel& model, const PushState& state);

struct PushRun {
  std::vector<PushSample> history;
  PushState final_state;
  PushMotion motion;
  double wall_s = 0;             // time it took to compute
};
PushRun run_push(const PushModel& model, const PushRunOptions& options);

// Planner: where a particle ends up when pushed `distance_m` of stage travel
// along `direction` (a vector in the sample plane) from `start_xy`, the
// push simulated in that direction to the cantilever (push_direction_rad
// with the beam at `cantilever_angle_rad`). Runs the simulator without a
// history (a few ms for micrometres).
struct PushPrediction {
  Vec2 final_xy_m{0, 0};
  double displacement_m = 0;     // along the push
  PushBehaviour behaviour = PushBehaviour::stuck;
  double shear_point_m = 0;      // stage travel before the particle moved
};
PushPrediction predict_push(const PushModel& model, const Vec2& start_xy_m, const Vec2& direction,
                            double distance_m, double cantilever_angle_rad = 0);

}  // namespace telenano::physics
