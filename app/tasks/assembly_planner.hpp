// Planning a 2-D assembly by pushing (thesis Sec. 7.5.4, Figs. 7.23-7.24):
// several particles are pushed into a user-drawn line or pattern. The
// planner decides which particle goes to which target, in which order, and
// from which side the tip approaches each, so that no push runs a particle
// (or the tip) into another particle.
//
// Model (sample plane, metres): particles are discs of their radius. A push
// leg moves one particle in a straight line from A to B (task T3); the tip
// lands R = R_t + 3 R_a behind A (Eq. 7.17), comes in to the contact and
// follows the particle. A leg is clear when, for every other particle j at
// its current position,
//   - the pushed particle's swept disc keeps r_i + r_j + clearance from j,
//   - the tip's path (landing point to the end of the push) keeps
//     r_j + R_t + clearance from j,
//   - the landing point and B lie inside the workspace (when one is given).
//
// Algorithm:
//   1. assignment: the targets are matched to the movable particles so that
//      the total push length is least (Hungarian method, O(n^2 m));
//   2. order: greedily, among the moves whose straight leg is clear now, the
//      one whose target blocks the fewest of the remaining straight legs
//      (then the shortest) goes next; its particle then sits at its target;
//   3. detours: when no straight leg is clear, two-leg pushes through a
//      waypoint beside each blocking particle (both sides, several offsets)
//      are tried and the shortest clear one is taken;
//   4. otherwise the plan is infeasible and says which particle blocks which.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace telenano::tasks {

struct PlannerParticle {
  Eigen::Vector2d center_m{0, 0};
  double radius_m = 0;
  bool movable = true;  // false: an obstacle only
};

struct PlannerOptions {
  // R_t: the caller's parameter set has it (tip_radius_m); no default here.
  explicit PlannerOptions(double tip_radius) : tip_radius_m(tip_radius) {}
  double tip_radius_m;
  double clearance_m = -1;        // < 0: a quarter of the smallest radius
  double in_place_m = -1;         // a particle this close to its target needs no push; < 0: clearance / 2
  double cantilever_angle_rad = 0;  // the beam on the sample, for each leg's phi (physics::push_direction_rad)
  // Workspace (sample coordinates), when the particles must stay inside.
  std::optional<Eigen::Vector2d> workspace_min_m, workspace_max_m;
};

struct PushLeg {
  Eigen::Vector2d from_m{0, 0}, to_m{0, 0};
  Eigen::Vector2d direction{1, 0};       // unit, from -> to
  double length_m = 0;
  Eigen::Vector2d landing_point_m{0, 0}; // where the tip comes down (Eq. 7.17's P' seen on the sample)
  double approach_angle_rad = 0;         // direction the tip comes from (atan2 of -direction)
  double push_direction_rad = 0;         // phi: the push to the cantilever (push_direction_deg of the model)
};

struct PlannedMove {
  int particle = -1, target = -1;
  std::vector<PushLeg> legs;  // empty: already in place
  double length_m = 0;
};

struct AssemblyPlan {
  bool feasible = false;
  std::string why;                 // when not feasible
  std::vector<int> particle_of_target;
  std::vector<PlannedMove> moves;  // in execution order
  double total_push_m = 0;
  double clearance_m = 0;          // the one used
};

AssemblyPlan plan_assembly(const std::vector<PlannerParticle>& particles, const std::vector<Eigen::Vector2d>& targets,
                           const PlannerOptions& options);

// A straight leg of particle `moving` from its position in `positions` to `to`.
PushLeg make_leg(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double particle_radius_m,
                 double tip_radius_m, double cantilever_angle_rad = 0);
// Whether the leg is clear of the other particles (at `positions`), the tip
// of options.tip_radius_m included; the first one in the way in *blocker
// (-1 when clear).
bool leg_is_clear(const PushLeg& leg, int moving, const std::vector<Eigen::Vector2d>& positions,
                  const std::vector<double>& radii, double clearance_m, const PlannerOptions& options,
                  int* blocker = nullptr);

// Targets spread evenly along a polyline (at least 2 vertices), both ends
// included; count >= 1 (one target: the polyline's middle by length).
std::vector<Eigen::Vector2d> targets_on_polyline(const std::vector<Eigen::Vector2d>& vertices, int count);

// Minimum-cost assignment (Hungarian method): cost is rows x cols with
// rows <= cols; returns the column of each row.
std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost);

}  // namespace telenano::tasks
