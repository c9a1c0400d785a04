#include "haptics/session/snapshot_scene.hpp"

namespace telenano::haptics {

core::TipState tip_state(const TeleopSnapshot& s, double apex_radius_m) {
  core::TipState tip;
  tip.apex_m = Eigen::Vector3d(s.tip_x_m, s.tip_y_m, s.surface_height_m + s.gap_m);
  tip.radius_m = apex_radius_m;
  tip.in_contact = s.contact;
  return tip;
}

void SceneBuilder::update(core::Scene& scene, const TeleopSnapshot& s) {
  const core::TipState tip = tip_state(s, radius_m_);
  if (!path_.empty() && s.t_s < path_.back().t_s) path_.clear();  // a new session
  path_.push_back({s.t_s, tip.apex_m});
  while (!path_.empty() && s.t_s - path_.front().t_s > scene.trail_duration_s) path_.pop_front();
  scene.trail.clear();
  for (const Stamped& p : path_) scene.trail.push_back({p.position_m, s.t_s - p.t_s});
  scene.tip = tip;
}

}  // namespace telenano::haptics
