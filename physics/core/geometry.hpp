// Plane geometry shared by the virtual samples (the digit's strokes) and the
// assembly planner (a push path's clearance), in metres.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace telenano::core {

// Distance from p to the segment [a, b] (to a when a == b).
inline double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace telenano::core
