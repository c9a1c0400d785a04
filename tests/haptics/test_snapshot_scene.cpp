// Snapshot -> scene for the views: the apex position and the trail.
#include <gtest/gtest.h>

#include "haptics/session/snapshot_scene.hpp"

using namespace telenano;
using namespace telenano::haptics;

TEST(SnapshotScene, ApexAndTrail) {
  core::Scene scene;
  scene.trail_duration_s = 1.05;
  SceneBuilder builder(20e-9);
  TeleopSnapshot s;
  for (int i = 0; i <= 30; ++i) {
    s.t_s = 0.1 * i;
    s.tip_x_m = 1e-6 * i, s.tip_y_m = 2e-6, s.surface_height_m = 5e-9, s.gap_m = -1e-9, s.contact = true;
    builder.update(scene, s);
  }
  ASSERT_TRUE(scene.tip);
  EXPECT_NEAR(scene.tip->apex_m.x(), 30e-6, 1e-15);
  EXPECT_NEAR(scene.tip->apex_m.z(), 4e-9, 1e-18);  // surface + gap (indented by 1 nm)
  EXPECT_TRUE(scene.tip->in_contact);
  EXPECT_DOUBLE_EQ(scene.tip->radius_m, 20e-9);
  ASSERT_EQ(scene.trail.size(), 11u);  // 2.0 .. 3.0 s (1.05 s kept)
  EXPECT_NEAR(scene.trail.front().age_s, 1.0, 1e-9);
  EXPECT_NEAR(scene.trail.back().age_s, 0.0, 1e-12);
}
