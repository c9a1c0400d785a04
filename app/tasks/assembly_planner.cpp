#include "app/tasks/assembly_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/core/error.hpp"
#include "physics/core/geometry.hpp"
#include "physics/pushing/push_model.hpp"

namespace telenano::tasks {

using Vec2 = Eigen::Vector2d;

std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t n = cost.size();
  if (n == 0) return {};
  const std::size_t m = cost[0].size();
  if (m < n) throw InputError("assignment: more rows than columns");
  for (const auto& row : cost)
    if (row.size() != m) throw InputError("assignment: ragged cost matrix");
  // Potentials u (rows), v (columns); p[j]: the row matched to column j
  // (1-based, 0 = none); way[j]: the previous column on the augmenting path.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column_of_row(n, -1);
  for (std::size_t j = 1; j <= m; ++j)
    if (p[j] != 0) column_of_row[p[j] - 1] = int(j - 1);
  return column_of_row;
}

std::vector<Vec2> targets_on_polyline(const std::vector<Vec2>& vertices, int count) {
  if (vertices.size() < 2) throw InputError("pattern: a line needs at least 2 points");
  if (count < 1) throw InputError("pattern: at least one target is needed");
  std::vector<double> cumulative{0.0};
  for (std::size_t i = 1; i < vertices.size(); ++i)
    cumulative.push_back(cumulative.back() + (vertices[i] - vertices[i - 1]).norm());
  const double total = cumulative.back();
  if (!(total > 0)) throw InputError("pattern: the line has no length");
  std::vector<Vec2> out;
  for (int k = 0; k < count; ++k) {
    const double s = count == 1 ? 0.5 * total : total * double(k) / double(count - 1);
    std::size_t seg = 1;
    while (seg + 1 < cumulative.size() && cumulative[seg] < s) ++seg;
    const double len = cumulative[seg] - cumulative[seg - 1];
    const double t = len > 0 ? (s - cumulative[seg - 1]) / len : 0.0;
    out.push_back(vertices[seg - 1] + std::clamp(t, 0.0, 1.0) * (vertices[seg] - vertices[seg - 1]));
  }
  return out;
}

PushLeg make_leg(const Vec2& from, const Vec2& to, double particle_radius_m, double tip_radius_m,
                 double cantilever_angle_rad) {
  PushLeg leg;
  leg.from_m = from;
  leg.to_m = to;
  leg.length_m = (to - from).norm();
  leg.direction = leg.length_m > 0 ? Vec2((to - from) / leg.length_m) : Vec2(1, 0);
  leg.landing_point_m = from - (tip_radius_m + 3 * particle_radius_m) * leg.direction;  // Eq. 7.17
  leg.approach_angle_rad = std::atan2(-leg.direction.y(), -leg.direction.x());
  leg.push_direction_rad = physics::push_direction_rad(leg.direction, cantilever_angle_rad);
  return leg;
}

namespace {

bool inside(const Vec2& p, const PlannerOptions& o) {
  if (o.workspace_min_m && (p.x() < o.workspace_min_m->x() || p.y() < o.workspace_min_m->y())) return false;
  if (o.workspace_max_m && (p.x() > o.workspace_max_m->x() || p.y() > o.workspace_max_m->y())) return false;
  return true;
}

}  // namespace

bool leg_is_clear(const PushLeg& leg, int moving, const std::vector<Vec2>& positions, const std::vector<double>& radii,
                  double clearance_m, const PlannerOptions& options, int* blocker) {
  if (blocker) *blocker = -1;
  const double tip_radius_m = options.tip_radius_m;
  const double ri = radii[std::size_t(moving)];
  const Vec2 tip_start = leg.landing_point_m;
  const Vec2 tip_end = leg.to_m - (ri + tip_radius_m) * leg.direction;
  if (!inside(leg.landing_point_m, options) || !inside(leg.to_m, options)) return false;
  for (std::size_t j = 0; j < positions.size(); ++j) {
    if (int(j) == moving) continue;
    const double rj = radii[j];
    const bool hit = core::distance_to_segment(positions[j], leg.from_m, leg.to_m) < ri + rj + clearance_m ||
                     core::distance_to_segment(positions[j], tip_start, tip_end) < rj + tip_radius_m + clearance_m;
    if (hit) {
      if (blocker) *blocker = int(j);
      return false;
    }
  }
  return true;
}

AssemblyPlan plan_assembly(const std::vector<PlannerParticle>& particles, const std::vector<Vec2>& targets,
                           const PlannerOptions& options) {
  AssemblyPlan plan;
  std::vector<int> movable;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (!(particles[i].radius_m > 0) || !particles[i].center_m.allFinite())
      throw InputError("planner: particle " + std::to_string(i) + " has no valid centre or radius");
    smallest = std::min(smallest, particles[i].radius_m);
    if (particles[i].movable) movable.push_back(int(i));
  }
  for (const auto& t : targets)
    if (!t.allFinite()) throw InputError("planner: a target is not finite");
  if (targets.empty()) {
    plan.feasible = true;
    return plan;
  }
  if (targets.size() > movable.size()) {
    plan.why = std::to_string(targets.size()) + " targets but only " + std::to_string(movable.size()) +
               " movable particles";
    return plan;
  }
  const double clearance = options.clearance_m >= 0 ? options.clearance_m : 0.25 * smallest;
  const double in_place = options.in_place_m >= 0 ? options.in_place_m : 0.5 * clearance;
  plan.clearance_m = clearance;
  const double rt = options.tip_radius_m;

  // Targets must leave room for the particles they receive.
  for (std::size_t a = 0; a < targets.size(); ++a)
    for (std::size_t b = a + 1; b < targets.size(); ++b)
      if ((targets[a] - targets[b]).norm() < 2 * smallest + clearance) {
        plan.why = "targets " + std::to_string(a) + " and " + std::to_string(b) +
                   " are closer than two particle radii plus the clearance";
        return plan;
      }

  // 1. Assignment: least total push length.
  std::vector<std::vector<double>> cost(targets.size(), std::vector<double>(movable.size()));
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (std::size_t k = 0; k < movable.size(); ++k)
      cost[t][k] = (particles[std::size_t(movable[k])].center_m - targets[t]).norm();
  const std::vector<int> column = min_cost_assignment(cost);
  plan.particle_of_target.resize(targets.size());
  for (std::size_t t = 0; t < targets.size(); ++t) plan.particle_of_target[t] = movable[std::size_t(column[t])];

  std::vector<Vec2> pos;
  std::vector<double> radii;
  for (const auto& p : particles) pos.push_back(p.center_m), radii.push_back(p.radius_m);

  // 2.-3. Order (and detours), greedily.
  std::vector<int> remaining;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const int p = plan.particle_of_target[t];
    if ((pos[std::size_t(p)] - targets[t]).norm() <= in_place) {
      plan.moves.push_back({p, int(t), {}, 0.0});
    } else {
      remaining.push_back(int(t));
    }
  }
  auto leg_of = [&](const Vec2& from, const Vec2& to, double radius) {
    return make_leg(from, to, radius, rt, options.cantilever_angle_rad);
  };
  auto straight = [&](int t) {
    const int p = plan.particle_of_target[std::size_t(t)];
    return leg_of(pos[std::size_t(p)], targets[std::size_t(t)], radii[std::size_t(p)]);
  };
  while (!remaining.empty()) {
    int best = -1, best_blocks = 0;
    double best_length = 0;
    std::vector<PushLeg> best_legs;
    for (int t : remaining) {
      const int p = plan.particle_of_target[std::size_t(t)];
      const PushLeg leg = straight(t);
      if (!leg_is_clear(leg, p, pos, radii, clearance, options)) continue;
      // How many of the other remaining straight legs the particle at its
      // target would block.
      std::vector<Vec2> after = pos;
      after[std::size_t(p)] = targets[std::size_t(t)];
      int blocks = 0;
      for (int u : remaining) {
        if (u == t) continue;
        const int q = plan.particle_of_target[std::size_t(u)];
        const PushLeg other = leg_of(after[std::size_t(q)], targets[std::size_t(u)], radii[std::size_t(q)]);
        if (!leg_is_clear(other, q, after, radii, clearance, options)) ++blocks;
      }
      if (best < 0 || blocks < best_blocks || (blocks == best_blocks && leg.length_m < best_length)) {
        best = t, best_blocks = blocks, best_length = leg.length_m, best_legs = {leg};
      }
    }
    if (best < 0) {
      // Detours: two legs through a waypoint beside a blocking particle.
      for (int t : remaining) {
        const int p = plan.particle_of_target[std::size_t(t)];
        const PushLeg leg = straight(t);
        int blocker = -1;
        leg_is_clear(leg, p, pos, radii, clearance, options, &blocker);
        std::vector<Vec2> candidates;
        const Vec2 normal(-leg.direction.y(), leg.direction.x());
        for (std::size_t j = 0; j < pos.size(); ++j) {
          if (int(j) == p) continue;
          if (core::distance_to_segment(pos[j], leg.from_m, leg.to_m) > 3 * (radii[std::size_t(p)] + radii[j]) + clearance)
            continue;
          for (double k : {1.2, 1.6, 2.2, 3.0})
            for (double side : {-1.0, 1.0})
              candidates.push_back(pos[j] + side * k * (radii[std::size_t(p)] + radii[j] + clearance + rt) * normal);
        }
        for (const Vec2& w : candidates) {
          const PushLeg a = leg_of(pos[std::size_t(p)], w, radii[std::size_t(p)]);
          if (a.length_m < in_place || !leg_is_clear(a, p, pos, radii, clearance, options)) continue;
          std::vector<Vec2> mid = pos;
          mid[std::size_t(p)] = w;
          const PushLeg b = leg_of(w, targets[std::size_t(t)], radii[std::size_t(p)]);
          if (!leg_is_clear(b, p, mid, radii, clearance, options)) continue;
          const double length = a.length_m + b.length_m;
          if (best < 0 || length < best_length) best = t, best_length = length, best_legs = {a, b};
        }
      }
    }
    if (best < 0) {
      const int t = remaining.front();
      const int p = plan.particle_of_target[std::size_t(t)];
      int blocker = -1;
      leg_is_clear(straight(t), p, pos, radii, clearance, options, &blocker);
      plan.why = "particle " + std::to_string(p) + " cannot reach target " + std::to_string(t) +
                 (blocker >= 0 ? ": particle " + std::to_string(blocker) + " is in the way"
                               : ": the push leaves the workspace") +
                 " and no detour is clear";
      plan.moves.clear();
      return plan;
    }
    const int p = plan.particle_of_target[std::size_t(best)];
    plan.moves.push_back({p, best, best_legs, best_length});
    plan.total_push_m += best_length;
    pos[std::size_t(p)] = targets[std::size_t(best)];
    remaining.erase(std::find(remaining.begin(), remaining.end(), best));
  }
  plan.feasible = true;
  return plan;
}

}  // namespace telenano::tasks
