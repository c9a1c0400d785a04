// The T3 geometry (Eq. 7.16-7.18) and the assembly planner (Fig. 7.24).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/tasks/assembly_planner.hpp"
#include "app/tasks/push_task_geometry.hpp"
#include "physics/core/error.hpp"
#include "physics/core/geometry.hpp"

using namespace telenano;

using Eigen::Vector2d;

namespace {
// The planner's options for a 30 nm tip (the thesis' R_t of Sec. 7.5.4).
const tasks::PlannerOptions kTip(30e-9);
}  // namespace

TEST(PushTaskGeometry, Eq716To718) {
  const Vector2d M(0, 0), O(10e-6, 5e-6), T(7e-6, 9e-6);
  const double rt = 30e-9, ra = 1e-6;
  const tasks::PushTaskGeometry g = tasks::push_task_geometry(M, O, T, rt, ra);
  // Eq. 7.16: dx = -3 um, dy = 4 um, theta = atan(4/3), s_x = -1, s_y = +1.
  EXPECT_NEAR(g.theta_rad, std::atan2(4.0, 3.0), 1e-12);
  EXPECT_EQ(g.sign_x, -1.0);
  EXPECT_EQ(g.sign_y, 1.0);
  EXPECT_NEAR(g.length_m, 5e-6, 1e-18);
  EXPECT_NEAR(g.direction.x(), -0.6, 1e-12);
  EXPECT_NEAR(g.direction.y(), 0.8, 1e-12);
  // Eq. 7.17: P' = M + R (s_x cos, s_y sin), R = R_t + 3 R_a.
  EXPECT_NEAR(g.approach_radius_m, 3.03e-6, 1e-18);
  EXPECT_NEAR(g.approach_point_m.x(), -0.6 * 3.03e-6, 1e-18);
  EXPECT_NEAR(g.approach_point_m.y(), 0.8 * 3.03e-6, 1e-18);
  // Eq. 7.18: S = P - dL (s_x cos, s_y sin).
  const Vector2d P(1e-6, 2e-6);
  const Vector2d S = tasks::push_end_point(g, P);
  EXPECT_NEAR(S.x(), 1e-6 + 3e-6, 1e-18);
  EXPECT_NEAR(S.y(), 2e-6 - 4e-6, 1e-18);
  // A push straight along +y: dx = 0 (sign(0) taken as +1, cos theta = 0).
  const tasks::PushTaskGeometry v = tasks::push_task_geometry(M, O, Vector2d(10e-6, 8e-6), rt, ra);
  EXPECT_NEAR(v.direction.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.direction.y(), 1.0, 1e-15);
  EXPECT_THROW(tasks::push_task_geometry(M, O, O, rt, ra), telenano::InputError);
}

TEST(Assignment, HungarianFindsTheCheapestMatching) {
  // Greedy (row by row, cheapest column) would take 1 + 100; the optimum is 2 + 3.
  const std::vector<std::vector<double>> cost = {{1, 2}, {3, 100}};
  const std::vector<int> a = tasks::min_cost_assignment(cost);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(a[1], 0);
  // Rectangular: 2 targets, 4 particles; brute force check of the optimum.
  const std::vector<std::vector<double>> c2 = {{4, 1, 3, 9}, {2, 0, 5, 3}};
  const std::vector<int> b = tasks::min_cost_assignment(c2);
  double best = 1e300;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (i != j) best = std::min(best, c2[0][std::size_t(i)] + c2[1][std::size_t(j)]);
  EXPECT_DOUBLE_EQ(c2[0][std::size_t(b[0])] + c2[1][std::size_t(b[1])], best);
}

TEST(AssemblyPlanner, TargetsOnAPolyline) {
  const auto t = tasks::targets_on_polyline({Vector2d(0, 0), Vector2d(4e-6, 0), Vector2d(4e-6, 4e-6)}, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR((t[2] - Vector2d(4e-6, 0)).norm(), 0, 1e-18);  // the corner is half way
  EXPECT_NEAR((t[4] - Vector2d(4e-6, 4e-6)).norm(), 0, 1e-18);
  EXPECT_NEAR((t[1] - Vector2d(2e-6, 0)).norm(), 0, 1e-18);
}

TEST(AssemblyPlanner, StraightPushesWhenNothingIsInTheWay) {
  const std::vector<tasks::PlannerParticle> p = {{Vector2d(2e-6, 2e-6), 0.5e-6}, {Vector2d(2e-6, 10e-6), 0.5e-6}};
  const std::vector<Vector2d> t = {Vector2d(6e-6, 5e-6), Vector2d(6e-6, 7e-6)};
  const tasks::AssemblyPlan plan = tasks::plan_assembly(p, t, kTip);
  ASSERT_TRUE(plan.feasible) << plan.why;
  ASSERT_EQ(plan.moves.size(), 2u);
  // Least total length: the upper particle to the upper target.
  EXPECT_EQ(plan.particle_of_target[0], 0);
  EXPECT_EQ(plan.particle_of_target[1], 1);
  for (const auto& m : plan.moves) EXPECT_EQ(m.legs.size(), 1u);
  // The tip lands R_t + 3 R_a behind the particle, against the push.
  const tasks::PushLeg& leg = plan.moves[0].legs[0];
  EXPECT_NEAR((leg.from_m - leg.landing_point_m).norm(), 30e-9 + 1.5e-6, 1e-15);
  EXPECT_NEAR((leg.from_m - leg.landing_point_m).normalized().dot(leg.direction), 1.0, 1e-12);
}

TEST(AssemblyPlanner, OrdersPushesSoThatPlacedParticlesDoNotBlockLaterOnes) {
  // Two particles on the x axis pushed to a line further along x: the far
  // target must be filled first, or the near one blocks the way.
  const double r = 0.5e-6;
  const std::vector<tasks::PlannerParticle> p = {{Vector2d(0, 0), r}, {Vector2d(0, 0.3e-6 + 4 * r), r}};
  const std::vector<Vector2d> t = {Vector2d(6e-6, 0), Vector2d(10e-6, 0)};
  const tasks::AssemblyPlan plan = tasks::plan_assembly(p, t, kTip);
  ASSERT_TRUE(plan.feasible) << plan.why;
  // Whatever the assignment, replay the plan and check every leg was clear
  // when it ran, and that the far target (10 um) was filled first.
  std::vector<Vector2d> pos = {p[0].center_m, p[1].center_m};
  const std::vector<double> radii = {r, r};
  EXPECT_EQ(plan.moves.front().target, 1);
  for (const auto& m : plan.moves) {
    for (const auto& leg : m.legs) {
      EXPECT_TRUE(tasks::leg_is_clear(leg, m.particle, pos, radii, plan.clearance_m, kTip));
      pos[std::size_t(m.particle)] = leg.to_m;
    }
  }
  EXPECT_LT((pos[std::size_t(plan.particle_of_target[0])] - t[0]).norm(), 1e-15);
  EXPECT_LT((pos[std::size_t(plan.particle_of_target[1])] - t[1]).norm(), 1e-15);
}

TEST(AssemblyPlanner, DetoursAroundAnObstacle) {
  const double r = 0.5e-6;
  // An immovable particle right on the straight path.
  std::vector<tasks::PlannerParticle> p = {{Vector2d(0, 0), r}, {Vector2d(4e-6, 0), r, false}};
  const std::vector<Vector2d> t = {Vector2d(8e-6, 0)};
  const tasks::AssemblyPlan plan = tasks::plan_assembly(p, t, kTip);
  ASSERT_TRUE(plan.feasible) << plan.why;
  ASSERT_EQ(plan.moves.size(), 1u);
  ASSERT_EQ(plan.moves[0].legs.size(), 2u);
  const std::vector<double> radii = {r, r};
  std::vector<Vector2d> pos = {p[0].center_m, p[1].center_m};
  for (const auto& leg : plan.moves[0].legs) {
    EXPECT_TRUE(tasks::leg_is_clear(leg, 0, pos, radii, plan.clearance_m, kTip));
    // The swept disc keeps its distance from the obstacle.
    EXPECT_GE(core::distance_to_segment(p[1].center_m, leg.from_m, leg.to_m), 2 * r + plan.clearance_m);
    pos[0] = leg.to_m;
  }
  EXPECT_LT((pos[0] - t[0]).norm(), 1e-15);
  EXPECT_LT(plan.total_push_m, 12e-6);  // not a wild detour
}

TEST(AssemblyPlanner, InfeasibleProblemsSayWhy) {
  const double r = 0.5e-6;
  const std::vector<tasks::PlannerParticle> p = {{Vector2d(0, 0), r}};
  EXPECT_FALSE(tasks::plan_assembly(p, {Vector2d(5e-6, 0), Vector2d(9e-6, 0)}, kTip).feasible);
  // A target inside a fixed particle cannot be reached.
  const std::vector<tasks::PlannerParticle> q = {{Vector2d(0, 0), r}, {Vector2d(5e-6, 0), r, false}};
  const tasks::AssemblyPlan plan = tasks::plan_assembly(q, {Vector2d(5.2e-6, 0)}, kTip);
  EXPECT_FALSE(plan.feasible);
  EXPECT_NE(plan.why.find("particle 1"), std::string::npos) << plan.why;
  // Targets closer than two radii.
  const std::vector<tasks::PlannerParticle> two = {{Vector2d(0, 0), r}, {Vector2d(0, 5e-6), r}};
  EXPECT_FALSE(tasks::plan_assembly(two, {Vector2d(9e-6, 0), Vector2d(9e-6, 0.6e-6)}, kTip).feasible);
}
