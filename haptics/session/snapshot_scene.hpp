// From the loop's snapshot to what the views draw (physics/core/scene.hpp): the
// tip apex in the sample frame, (tip x, tip y, surface height + gap), and its
// recent path. UI thread only, after TeleopSession::latest(); it allocates
// (the trail), the loop never calls it.
#pragma once

#include <deque>

#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/scene.hpp"

namespace telenano::haptics {

core::TipState tip_state(const TeleopSnapshot& snapshot, double apex_radius_m);

class SceneBuilder {
 public:
  explicit SceneBuilder(double apex_radius_m) : radius_m_(apex_radius_m) {}
  // Sets scene.tip, and scene.trail to the tip's positions of the last
  // scene.trail_duration_s (oldest first, ages relative to this snapshot).
  void update(core::Scene& scene, const TeleopSnapshot& snapshot);

 private:
  struct Stamped {
    double t_s;
    Eigen::Vector3d position_m;
  };
  double radius_m_;
  std::deque<Stamped> path_;
};

}  // namespace telenano::haptics
