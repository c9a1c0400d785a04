#include "app/tasks/slave_task_rig.hpp"

#include <cmath>

namespace telenano::tasks {

using Eigen::Vector3d;

SlaveTaskRig::SlaveTaskRig(haptics::SlaveDevice& slave, const Vector3d& stage_at_open_m, double noise_pp_V)
    : slave_(slave), origin_task_m_(stage_at_open_m), noise_pp_V_(noise_pp_V), clock_(slave) {
  const haptics::SlaveSample s = slave_.measure();
  origin_slave_m_ = Vector3d(s.x_m, s.y_m, s.z_m);
  take(s);
}

void SlaveTaskRig::take(const haptics::SlaveSample& s) noexcept {
  last_ = s;
  reading_.time_s = time_s_;
  reading_.stage_m = Vector3d(s.x_m, s.y_m, s.z_m) - origin_slave_m_ + origin_task_m_;
  reading_.deflection_V = s.deflection_V;
  reading_.saturated = s.deflection_saturated;
}

void SlaveTaskRig::step(double dt_s, const Vector3d& ref) noexcept {
  if (!last_.fault && ref.allFinite()) {
    const Vector3d to = ref - origin_task_m_ + origin_slave_m_;
    slave_.command_z(to.z());
    slave_.set_xy(to.x(), to.y());
  }
  if (slave_.specs().simulated) slave_.advance(time_s_, dt_s);
  else clock_.tick();  // the same advance, then the wall-clock wait (its tick is kTaskTick_s's 1 ms)
  time_s_ += dt_s;
  take(slave_.read());
}

void SlaveTaskRig::set_soft_limit(double z_m) { slave_.set_soft_limit(slave_z(z_m)); }

}  // namespace telenano::tasks
