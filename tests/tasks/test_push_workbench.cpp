// The pushing mode's engine (app/tasks/push_workbench.hpp) without a window: the
// calibrations on the worker thread, a click on a particle and one on its
// target, the plan, T3 with the predictive display, and the comparison
// with the post-push image.
#include <gtest/gtest.h>

#include <algorithm>

#include <chrono>
#include <thread>

#include "app/tasks/push_workbench.hpp"
#include "physics/core/geometry.hpp"

using namespace telenano;
using Eigen::Vector2d;

namespace {

bool wait_idle(const tasks::PushWorkbench& wb, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (wb.busy()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// A target `distance` from particle i, in the image direction that keeps it
// farthest from the other particles (and inside the sample).
Vector2d clear_target_px(const tasks::AssemblySetup& setup, const tasks::PushLive& live, std::size_t i, double distance_m) {
  const auto& truth = live.truth;
  const Vector2d p = setup.camera.pixel_of(truth[i].center_m, live.tip_over_sample_m);
  const double d_px = distance_m / setup.camera.frame.scale_m_per_px;
  Vector2d best = p;
  double best_clear = -1;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 16;
    const Vector2d t = p + d_px * Vector2d(std::cos(a), std::sin(a));
    const Vector2d q = setup.camera.sample_of(t, live.tip_over_sample_m);
    if (q.x() < 3e-6 || q.y() < 3e-6 || q.x() > 27e-6 || q.y() > 27e-6) continue;
    double clear = 1e300;
    for (std::size_t j = 0; j < truth.size(); ++j) {
      if (j == i) continue;
      // Distance of the other particle to the push's segment.
      clear = std::min(clear, core::distance_to_segment(truth[j].center_m, truth[i].center_m, q));
    }
    if (clear > best_clear) best_clear = clear, best = t;
  }
  return best;
}

}  // namespace

TEST(PushWorkbench, ClickedParticleIsPushedToItsClickedTarget) {
  const tasks::AssemblySetup setup = tasks::pushing_mode_setup();
  tasks::PushWorkbench wb(setup);
  wb.set_speed(0);  // as fast as it runs
  // Nothing runs without the calibration; a click before it still detects.
  EXPECT_FALSE(wb.run({}, {}, vision::DetectMethod::components));
  ASSERT_TRUE(wb.calibrate());
  EXPECT_FALSE(wb.calibrate());  // one job at a time
  EXPECT_FALSE(wb.detect({100, 100}, vision::DetectMethod::components).has_value());  // busy
  ASSERT_TRUE(wait_idle(wb, 300));
  tasks::PushLive live = wb.live();
  ASSERT_TRUE(live.error.empty()) << live.error;
  ASSERT_TRUE(live.calibrated);
  // The calibrations report what the side panel shows (Eq. 7.14 residuals, tilt, tip).
  EXPECT_LT(live.calibration.find("frame")->find("rms_residual_px")->as_number(), 0.3);
  EXPECT_LT(std::abs(live.calibration.find("tilt")->find("phi_x_error_deg")->as_number()), 0.03);
  EXPECT_LT(live.calibration.find("tip")->find("tip_pixel_error_px")->as_number(), 2.0);

  // Every particle of the frozen image, each within a pixel of the truth
  // (the five of the sample; none under the cantilever here).
  const auto all = wb.detect_all(vision::DetectMethod::components);
  ASSERT_EQ(all.size(), live.truth.size());
  for (const auto& p : live.truth) {
    const Vector2d t = setup.camera.pixel_of(p.center_m, live.tip_over_sample_m);
    double best = 1e300;
    for (const auto& d : all) best = std::min(best, (d.center_px - t).norm());
    EXPECT_LT(best, 1.0);
  }
  // Click 3 px off particle 0's centre: both detectors find it within a pixel.
  const Vector2d truth_px = setup.camera.pixel_of(live.truth[0].center_m, live.tip_over_sample_m);
  for (auto method : {vision::DetectMethod::threshold, vision::DetectMethod::components}) {
    const auto d = wb.detect(truth_px + Vector2d(3, -2), method);
    ASSERT_TRUE(d && d->found);
    EXPECT_LT((d->center_px - truth_px).norm(), 1.0) << vision::detect_method_name(method);
  }
  const auto d = wb.detect(truth_px + Vector2d(3, -2), vision::DetectMethod::components);
  // No target: no plan, and it says why.
  std::string why;
  EXPECT_FALSE(wb.plan({{d->center_px, d->radius_px, std::nullopt}}, why).has_value());
  EXPECT_FALSE(why.empty());
  // A target 4 um away, clear of the others.
  const Vector2d target_px = clear_target_px(setup, live, 0, 4e-6);
  const std::vector<tasks::PushPick> picks = {{d->center_px, d->radius_px, target_px}};
  // The other four as obstacles (the GUI passes them): still one clear move.
  std::vector<Vector2d> others;
  for (const auto& a : all)
    if ((a.center_px - d->center_px).norm() > 3) others.push_back(a.center_px);
  EXPECT_EQ(others.size(), live.truth.size() - 1);
  const auto plan = wb.plan(picks, why, others);
  ASSERT_TRUE(plan && plan->plan.feasible) << why;
  ASSERT_EQ(plan->plan.moves.size(), 1u);
  ASSERT_TRUE(wb.run(*plan, picks, vision::DetectMethod::components));
  // While it runs the predictive display is published.
  bool saw_prediction = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (wb.busy() && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 300) {
    saw_prediction = saw_prediction || wb.live().model_started;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(wb.busy());
  EXPECT_TRUE(saw_prediction);
  live = wb.live();
  ASSERT_TRUE(live.error.empty()) << live.error;
  ASSERT_FALSE(live.legs.empty());
  const tasks::PushLegReport& leg = live.legs.back();
  EXPECT_FALSE(leg.failed) << leg.why;
  ASSERT_TRUE(leg.detected);
  // As `telenano assemble` (test_assemble_cli): detection ~5 nm, calibration
  // 0.3 % of the push, the push itself: well under 150 nm (measured ~20-60 nm).
  EXPECT_LT(leg.error_m, 150e-9);
  EXPECT_LT(leg.true_error_m, 150e-9);
  EXPECT_LT(leg.predicted_vs_detected_m, 150e-9);
  EXPECT_LT((leg.detected_px - target_px).norm(), 2.0);
  // The deflection trace of the push, measured and modelled.
  EXPECT_GT(live.trace_t_s.size(), 10u);
  EXPECT_EQ(live.trace_t_s.size(), live.trace_model_V.size());
}

TEST(PushWorkbench, AbortStopsAJobAndSaysSo) {
  tasks::PushWorkbench wb(tasks::pushing_mode_setup());
  ASSERT_TRUE(wb.calibrate());  // seconds of work at full speed
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  wb.abort();
  ASSERT_TRUE(wait_idle(wb, 10));
  EXPECT_TRUE(wb.spent());
  EXPECT_NE(wb.live().error.find("aborted"), std::string::npos) << wb.live().error;
  EXPECT_FALSE(wb.calibrate());
}
