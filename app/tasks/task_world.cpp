#include "app/tasks/task_world.hpp"

namespace telenano::tasks {

WorldView view_of(const VirtualTaskRig& rig) {
  WorldView v;
  v.time_s = rig.read().time_s;
  v.tip_over_sample_m = rig.tip_over_sample_m();
  v.tip_above_substrate_m = rig.tip_above_substrate_m();
  v.stage_true_m = rig.stage_true_m();
  v.particles = rig.particles();
  return v;
}

WorldView LocalTaskWorld::view() { return view_of(rig_); }

}  // namespace telenano::tasks
