// Force-controlled pushing (Sec. 7.4, Fig. 7.4, Eq. 7.13): H_xy on a
// synthetic trace, and the closed loop with the simulator as the plant.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/pushing/push_force_control.hpp"
#include "physics/pushing/push_run.hpp"

using namespace telenano;
using namespace telenano::physics;

TEST(PushForceControl, HxyFollowsTheStageUntilTheShearingPeak) {
  HxyEstimator h(5e-9, 0.1);
  // zeta_z rises with the stage to 10 nm at t = 1 s, then falls to 7 nm.
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    EXPECT_DOUBLE_EQ(h.update(t, 1e-9 * i, 1e-8 * t), 1e-9 * i) << "before the peak it is the stage";
  }
  EXPECT_FALSE(h.sheared());
  h.update(1.01, 101e-9, 9.5e-9);  // 5 % below: not yet
  EXPECT_FALSE(h.sheared());
  EXPECT_DOUBLE_EQ(h.update(1.02, 102e-9, 7e-9), 5e-9);  // 30 % below: the peak was at t = 1 s
  EXPECT_TRUE(h.sheared());
  EXPECT_DOUBLE_EQ(h.t_star_s(), 1.0);
  EXPECT_DOUBLE_EQ(h.stage_at_t_star_m(), 100e-9);
}

TEST(PushForceControl, ClosedLoopReachesTheTargetOnTheSample) {
  const PushModel m = make_push_model(load_params(
      TELENANO_SOURCE_DIR "/assets/params/thesis-7.5.4.json",
      parse_overrides("friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,"
                      "friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07")));
  ForceControlledPushOptions o;
  o.target_m = 1e-6;
  const ForceControlledPushResult r = force_controlled_push(m, o);
  ASSERT_TRUE(r.sheared);
  EXPECT_FALSE(r.stopped_on_saturation);
  // 2 nm: y° is the model's settled lab position; the steady sliding holds
  // the particle there to well below a nanometre.
  EXPECT_NEAR(r.true_displacement_m, 1e-6, 2e-9);
  EXPECT_NEAR(r.estimated_displacement_m, r.true_displacement_m, 2e-9);
  // The stage went further than the target by the particle's lab offset.
  EXPECT_GT(r.stage_travel_m, 1e-6);
  // Saturation stops the push (Sec. 7.5.4: the amplifier's -10 V).
  o.saturation_m = 1e-9;
  EXPECT_TRUE(force_controlled_push(m, o).stopped_on_saturation);
}
