#include "app/tasks/push_task_geometry.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::tasks {

PushTaskGeometry push_task_geometry(const Eigen::Vector2d& M, const Eigen::Vector2d& O, const Eigen::Vector2d& T,
                                    double tip_radius_m, double particle_radius_m) {
  if (!(tip_radius_m > 0) || !(particle_radius_m > 0))
    throw InputError("push geometry: the tip and particle radii must be > 0");
  if (!M.allFinite() || !O.allFinite() || !T.allFinite()) throw InputError("push geometry: a point is not finite");
  PushTaskGeometry g;
  g.delta_m = T - O;  // Eq. 7.16
  g.length_m = g.delta_m.norm();
  if (!(g.length_m > 0)) throw InputError("push geometry: the target is the particle's own position");
  g.theta_rad = std::atan2(std::abs(g.delta_m.y()), std::abs(g.delta_m.x()));
  g.sign_x = g.delta_m.x() < 0 ? -1.0 : 1.0;
  g.sign_y = g.delta_m.y() < 0 ? -1.0 : 1.0;
  g.direction = Eigen::Vector2d(g.sign_x * std::cos(g.theta_rad), g.sign_y * std::sin(g.theta_rad));
  g.approach_radius_m = tip_radius_m + 3 * particle_radius_m;  // Eq. 7.17
  g.approach_point_m = M + g.approach_radius_m * g.direction;
  return g;
}

Eigen::Vector2d push_end_point(const PushTaskGeometry& g, const Eigen::Vector2d& P) {
  return P - g.length_m * g.direction;  // Eq. 7.18
}

}  // namespace telenano::tasks
