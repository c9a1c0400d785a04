// Tasks T1-T3 of the task-based interface (thesis Sec. 7.5.2) on the
// virtual rig (app/tasks/task_rig.hpp), without the microscope: positions
// are handed over as the rig knows them, so these tests see the tasks and
// the rig alone.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "app/tasks/assembly_planner.hpp"
#include "app/tasks/push_tasks.hpp"
#include "app/tasks/task_rig.hpp"
#include "physics/params/params.hpp"
#include "physics/pushing/push_predictor.hpp"

using namespace telenano;

namespace tp = telenano::physics;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

tp::Params preset(const tp::ParamOverrides& o = {}) {
  return tp::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/thesis-7.5.4.json", o);
}

tasks::VirtualRigConfig config(const tp::Params& p, std::vector<tasks::RigParticle> particles, double tilt_x_deg = 0,
                            double tilt_y_deg = 0) {
  tasks::VirtualRigConfig c;
  c.params = p;
  c.particles = std::move(particles);
  const double bx = std::tan(tilt_x_deg * std::numbers::pi / 180), by = std::tan(tilt_y_deg * std::numbers::pi / 180);
  c.substrate = core::Plane{-bx * 20e-6 - by * 20e-6, bx, by};
  c.tip_over_sample_m = Vector2d(20e-6, 20e-6);
  c.start_height_m = 4e-6;
  return c;
}

// Run a task to its end on the rig; returns the ticks it took.
template <class Task>
long run(Task& task, tasks::VirtualTaskRig& rig, Vector3d& ref, double limit_s = 200) {
  const double dt = 1e-3;
  long n = 0;
  while (!task.finished() && n * dt < limit_s) {
    ref = task.tick(dt, rig.read());
    rig.step(dt, ref);
    ++n;
  }
  return n;
}

Vector3d reference_of(const tasks::VirtualTaskRig& rig) {
  const Vector3d s = rig.stage_true_m();
  return Vector3d(s.x(), s.y(), 0.0);
}

}  // namespace

TEST(ParkTask, ParksTheTipRaAboveTheSubstrate) {
  const tp::Params p = preset();
  tasks::VirtualTaskRig rig(config(p, {}));
  const tp::PushModel m = tp::make_push_model(p);
  tasks::TaskSettings s = tasks::task_settings_for(p, m);
  ASSERT_NEAR(s.park_height_m, 1e-6, 1e-15);  // h_set = R_a
  Vector3d ref = reference_of(rig);
  tasks::ParkTask t1;
  t1.start(ref, s);
  run(t1, rig, ref);
  ASSERT_TRUE(t1.finished());
  ASSERT_FALSE(t1.failed());
  // At contact the deflection held was zeta_set (1.3 V x 33 nm/V = 43 nm)
  // plus what the stage's lag added; retracting by h_set + that leaves the
  // tip R_a above the surface, to the stage noise (20 nm p-p LVDT, followed
  // by the loop) and the snap-in/adhesion offsets of a few nm.
  EXPECT_GT(t1.held_deflection_m(), 1.3 * 0.033e-6 * 0.9);
  EXPECT_NEAR(rig.tip_height_m(), 1e-6, 25e-9);

  // The printed form z = z_final - h_set leaves the tip the held deflection lower.
  tasks::VirtualTaskRig rig2(config(p, {}));
  s.retract_adds_deflection = false;
  ref = reference_of(rig2);
  t1.start(ref, s);
  run(t1, rig2, ref);
  EXPECT_NEAR(rig2.tip_height_m(), 1e-6 - t1.held_deflection_m(), 25e-9);
}

TEST(ParkTask, FailsWhenThereIsNoSurfaceWithinReach) {
  const tp::Params p = preset();
  tasks::VirtualRigConfig c = config(p, {});
  c.start_height_m = 30e-6;
  tasks::VirtualTaskRig rig(c);
  tasks::TaskSettings s = tasks::task_settings_for(p, tp::make_push_model(p));
  s.max_approach_m = 5e-6;
  s.approach_speed_m_per_s = 20e-6;
  Vector3d ref = reference_of(rig);
  tasks::ParkTask t1;
  t1.start(ref, s);
  run(t1, rig, ref);
  EXPECT_TRUE(t1.failed());
}

namespace {

struct PushOutcome {
  tasks::PushTaskResult result;
  Vector2d particle_final{0, 0};
  bool failed = false;
  double max_V = 0;
};

// T1 (park), then T3's input for a push from `from` to `to` (sample frame):
// world positions at the frozen frame, relative to the tip. `ref` is the
// stage reference, left where T1 parked it.
tasks::PushTaskInput park_and_frame(tasks::VirtualTaskRig& rig, const tasks::TaskSettings& s, const tp::Params& p,
                                    Vector3d& ref, const Vector2d& from, const Vector2d& to) {
  tasks::ParkTask t1;
  t1.start(ref, s);
  run(t1, rig, ref);
  const Vector2d frozen(ref.x(), ref.y());
  const Vector2d q_tip = rig.sample_under_tip(frozen);
  tasks::PushTaskInput in(p.tip.radius_m, p.particle.radius_m);
  in.tip_M_m = Vector2d::Zero();
  in.particle_O_m = from - q_tip;
  in.target_T_m = to - q_tip;
  in.frozen_stage_m = frozen;
  in.parked_z_m = t1.parked_z_m();
  in.parked_at_m = frozen;
  return in;
}

// T1 then T3 of the particle 0 to `target` (sample frame), positions exact.
PushOutcome push_once(const tp::Params& p, const Vector2d& particle, const Vector2d& target, tasks::PushControl control,
                      double tilt_x_deg = 0, const std::function<void(tasks::TaskSettings&)>& adjust = {}) {
  tasks::VirtualTaskRig rig(config(p, {{particle, p.particle.radius_m}}, tilt_x_deg, 0));
  tasks::TaskSettings s = tasks::task_settings_for(p, rig.push_model(0));
  s.control = control;
  if (adjust) adjust(s);
  Vector3d ref = reference_of(rig);
  const tasks::PushTaskInput in = park_and_frame(rig, s, p, ref, particle, target);
  tasks::PushTask t3;
  t3.start(in, s, ref);
  PushOutcome out;
  const double dt = 1e-3;
  for (long n = 0; !t3.finished() && n < 200000; ++n) {
    ref = t3.tick(dt, rig.read());
    rig.step(dt, ref);
    out.max_V = std::max(out.max_V, std::abs(rig.read().deflection_V));
  }
  out.result = t3.result();
  out.failed = t3.failed();
  out.particle_final = rig.particles()[0].center_m;
  return out;
}

}  // namespace

TEST(PushTask, PushesTheParticleToTheTargetWithHxy) {
  const tp::Params p = preset();
  const Vector2d particle(24e-6, 22e-6), target(28e-6, 19e-6);
  const PushOutcome o = push_once(p, particle, target, tasks::PushControl::hxy);
  ASSERT_FALSE(o.failed) << o.result.failure;
  EXPECT_TRUE(o.result.contact_found);
  EXPECT_TRUE(o.result.hxy_sheared);
  EXPECT_FALSE(o.result.stopped_on_saturation);
  // Positions are exact here: what is left is the push itself (the H_xy
  // settling offset against the rolling particle's real one, the stage's
  // lag and noise): tens of nm on a 5 um push.
  EXPECT_LT((o.particle_final - target).norm(), 60e-9);
}

// H_xy control runs the ramp past S and relies on the estimate to stop it.
// When the estimate never sees the shear (here blinded: a noise figure so
// large that no drop of the deflection counts), the push must stop at S as
// open control does, not run on 0.5 dL + 1 um further (the L pattern of
// docs/pushing.md overshot 5.5 and 11.4 um so before the guard).
TEST(PushTask, WithoutAShearSeenTheHxyPushStopsAtSAsOpenControlDoes) {
  const tp::Params p = preset();
  const Vector2d particle(24e-6, 22e-6), target(20e-6, 22e-6);
  const auto blind = [](tasks::TaskSettings& s) {
    s.touch_threshold_V = std::max(s.noise_pp_V, 1e-3);  // the touch as before
    s.noise_pp_V = 1e3;                                    // H_xy's drop test: 3 x noise, never met
  };
  const PushOutcome o = push_once(p, particle, target, tasks::PushControl::hxy, 0, blind);
  ASSERT_FALSE(o.failed) << o.result.failure;
  EXPECT_FALSE(o.result.hxy_sheared);
  EXPECT_TRUE(o.result.stopped_at_end_point);
  // Stopped within one tick's travel (1 um/s x 1 ms = 1 nm) past S.
  const Vector2d s_point = tasks::push_end_point(o.result.geometry, o.result.contact_stage_m);
  EXPECT_LT((o.result.end_stage_m - s_point).norm(), 2e-9);
  // Where open control leaves it (the next test: tens of nm past the target).
  const PushOutcome open = push_once(p, particle, target, tasks::PushControl::open);
  EXPECT_LT((o.particle_final - open.particle_final).norm(), 5e-9);
  // A push that saw its shear does not stop at S on this guard.
  const PushOutcome seen = push_once(p, particle, target, tasks::PushControl::hxy);
  EXPECT_TRUE(seen.result.hxy_sheared);
  EXPECT_FALSE(seen.result.stopped_at_end_point);
}

TEST(PushTask, OpenLoopPushOvershootsByTheTravelBeforeTheContactWasDetected) {
  const tp::Params p = preset();
  const Vector2d particle(24e-6, 22e-6), target(20e-6, 22e-6);
  const PushOutcome o = push_once(p, particle, target, tasks::PushControl::open);
  ASSERT_FALSE(o.failed) << o.result.failure;
  // The stage stopped at S (Eq. 7.18).
  const Vector2d s_point = tasks::push_end_point(o.result.geometry, o.result.contact_stage_m);
  EXPECT_LT((o.result.end_stage_m - s_point).norm(), 1e-9);
  // Eq. 7.18 counts dL from the contact point P, found when the deflection
  // reached the threshold; the particle (rolling at once in this set) had
  // been moving since the first touch, so it overshoots by the travel from
  // the touch to P, less the settling offset y° (a few nm). The touch is
  // known to the noise (1.7 nm of deflection p-p, i.e. ~10 nm of travel).
  const Vector2d dir = o.result.geometry.direction;
  const double along = (o.particle_final - target).dot(dir);
  const double touch_to_p = (o.result.contact_stage_m - o.result.touch_stage_m).dot(-dir);
  EXPECT_GT(touch_to_p, 0.0);
  EXPECT_NEAR(along, touch_to_p, 20e-9);
  const double across = std::abs((o.particle_final - target).dot(Vector2d(-dir.y(), dir.x())));
  EXPECT_LT(across, 20e-9);
}

TEST(PushTask, StopsOnDeflectionSaturation) {
  // High friction on both contacts (0.9/0.8): the particle rolls under a
  // load that grows with the travel until zeta_z passes 10 V x 33 nm/V
  // (330 nm, about 0.7 um of stage travel); the push must stop there
  // (Sec. 7.5.4), long before the 5 um it was asked for.
  const tp::Params p = preset({{"friction_static_particle_substrate", telenano::json::Value(0.9), "test"},
                               {"friction_kinetic_particle_substrate", telenano::json::Value(0.8), "test"},
                               {"friction_static_tip_particle", telenano::json::Value(0.9), "test"},
                               {"friction_kinetic_tip_particle", telenano::json::Value(0.8), "test"}});
  const Vector2d particle(24e-6, 22e-6), target(24e-6, 27e-6);
  const PushOutcome o = push_once(p, particle, target, tasks::PushControl::hxy);
  EXPECT_TRUE(o.result.stopped_on_saturation);
  EXPECT_GE(o.max_V, 0.999 * p.electronics.saturation_V);
  EXPECT_LT(o.result.push_travel_m, 1.5e-6);
  EXPECT_GT((o.particle_final - target).norm(), 3e-6);
}

TEST(ContactLineScan, RecoversTheRigSubstrateTilt) {
  const tp::Params p = preset();
  tasks::VirtualTaskRig rig(config(p, {}, 0.4, -0.2));
  const tasks::TaskSettings s = tasks::task_settings_for(p, tp::make_push_model(p));
  Vector3d ref = reference_of(rig);
  std::vector<double> line_s[2], line_z[2];
  // A line along x, then one along y (the stage moves -20 um, so the tip
  // travels +20 um over the sample).
  const Vector2d deltas[2] = {Vector2d(-20e-6, 0), Vector2d(0, -20e-6)};
  for (int k = 0; k < 2; ++k) {
    tasks::ContactLineScan scan;
    scan.start(ref, deltas[k], 201, s, 2e-6, 1e-6);
    run(scan, rig, ref);
    ASSERT_FALSE(scan.failed());
    ASSERT_EQ(scan.height_m().size(), 201u);
    for (std::size_t i = 0; i < scan.height_m().size(); ++i) {
      const Vector2d q = rig.sample_under_tip(scan.stage_m()[i]);
      line_s[k].push_back(k == 0 ? q.x() : q.y());
      line_z[k].push_back(scan.height_m()[i]);
    }
    // Back to the start for the next line, tip lifted.
    ref.x() -= deltas[k].x(), ref.y() -= deltas[k].y();
    for (int n = 0; n < 3000; ++n) rig.step(1e-3, ref);
  }
  const tasks::SurfaceTilt t = tasks::calibrate_surface_tilt(line_s[0], line_z[0], line_s[1], line_z[1]);
  // The closed z loop follows its LVDT (20 nm p-p): the heights scatter by
  // ~10 nm, i.e. ~2e-4 rad of slope over 20 um and 201 points.
  constexpr double kDeg = std::numbers::pi / 180;
  EXPECT_NEAR(t.phi_x_rad / kDeg, 0.4, 0.03);
  EXPECT_NEAR(t.phi_y_rad / kDeg, -0.2, 0.03);
  EXPECT_LT(t.x_line.rms_residual_m, 15e-9);
}

TEST(PushTask, APlannedLegIsSimulatedInItsDirectionToTheCantilever) {
  // The walk-through's legs come from -94 and 177 deg (approach_deg): the
  // leg's phi to the cantilever (beam toward -y, so phi = atan2(-d_x, d_y))
  // is what the rig and the predictive display push at, not the axis.
  const tp::Params p = preset();
  constexpr double deg = std::numbers::pi / 180;
  for (const double approach_deg : {-94.0, 177.0}) {
    const Vector2d particle(24e-6, 22e-6);
    const Vector2d d = -Vector2d(std::cos(approach_deg * deg), std::sin(approach_deg * deg));
    const tasks::PushLeg leg = tasks::make_leg(particle, particle + 3e-6 * d, p.particle.radius_m, p.tip.radius_m);
    EXPECT_NEAR(leg.approach_angle_rad, approach_deg * deg, 1e-12);
    const double phi = std::atan2(-d.x(), d.y());  // -4 deg and -93 deg
    EXPECT_NEAR(leg.push_direction_rad, phi, 1e-12) << approach_deg;

    tasks::VirtualTaskRig rig(config(p, {{particle, p.particle.radius_m}}));
    tasks::TaskSettings s = tasks::task_settings_for(p, rig.push_model(0));
    Vector3d ref = reference_of(rig);
    const tasks::PushTaskInput in = park_and_frame(rig, s, p, ref, leg.from_m, leg.to_m);
    const tp::PushModel nominal = tp::make_push_model(p, rig.config().push_options);
    tp::PushPredictor predictor(nominal, s.hxy_settle_m);
    tasks::PushTask t3;
    t3.start(in, s, ref, &predictor);
    double rig_phi = NAN, max_lateral = 0;
    for (long n = 0; !t3.finished() && n < 200000; ++n) {
      ref = t3.tick(1e-3, rig.read());
      rig.step(1e-3, ref);
      if (rig.contact().particle == 0) {
        rig_phi = rig.contact().push_direction_rad;
        max_lateral = std::max(max_lateral, std::abs(rig.contact().sample.zeta_lateral_m));
      }
    }
    ASSERT_FALSE(t3.failed()) << t3.result().failure;
    // The rig's direction is the smoothed stage velocity's at the touch: 2 deg.
    ASSERT_TRUE(std::isfinite(rig_phi)) << "no contact";
    EXPECT_NEAR(rig_phi, phi, 2 * deg) << approach_deg;
    // The predictor started on the leg's direction exactly.
    ASSERT_TRUE(predictor.started());
    EXPECT_NEAR(predictor.state().frame.direction_rad, phi, 1e-9) << approach_deg;
    // Across the beam the push twists the cantilever (zeta_lateral of the
    // in-plane force through C); near the axis the lateral signal is ~0.
    if (approach_deg == 177.0) {
      EXPECT_GT(max_lateral, 1e-11);
    }
    EXPECT_LT((rig.particles()[0].center_m - leg.to_m).norm(), 100e-9) << approach_deg;
  }
}
