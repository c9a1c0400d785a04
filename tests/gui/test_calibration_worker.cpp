// The calibration wizard's worker (app/gui/calibration_worker.hpp) without a
// window: a run cancelled at once on the simulated DAQ rig stops at its
// first tick and closes the rig with z ramped away by the rig file's
// retreat distance; a run done gives the same S as the command's code for
// the same slave; a slave that cannot be opened fails with its reason.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/edge/assets.hpp"
#include "app/gui/calibration_worker.hpp"

using namespace telenano;
using app::gui::CalibrationWorker;

namespace {

physics::Params thesis_set() { return physics::load_params(edge::preset_path("thesis-6.7.1")); }

// Waits (bounded: 60 s) for the worker to finish.
CalibrationWorker::Progress finished(CalibrationWorker& w) {
  for (int i = 0; i < 6000 && w.busy(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return w.progress();
}

}  // namespace

TEST(CalibrationWorker, CancelledAtOnceStopsAndLeavesTheRigRetracted) {
  const physics::Params params = thesis_set();
  CalibrationWorker w;
  app::SlaveOptions slave;
  slave.slave = "comedi:sim";
  ASSERT_TRUE(w.start(app::CalibrationKind::deflection, slave, params, app::default_calibration_settings(params)));
  EXPECT_FALSE(w.start(app::CalibrationKind::stage, slave, params, app::default_calibration_settings(params)))
      << "one calibration at a time";
  w.cancel();
  // The simulated board is not paced: how far the procedure got before the
  // flag was set depends on the scheduler; after it, at most the tick under
  // way runs (ProcedureClock checks the flag before each tick of 1 ms).
  const double at_cancel_s = w.progress().slave_time_s;
  const CalibrationWorker::Progress p = finished(w);
  EXPECT_EQ(p.state, CalibrationWorker::State::cancelled) << p.message;
  EXPECT_EQ(w.outcome(), nullptr);
  // thesis-daq-sim.json: retreat_distance_m 2 um at 20 um/s; the LVDT reads
  // the stage a few ms behind its ramp (and 20 nm p-p of noise).
  EXPECT_GT(p.backed_off_m, 1.5e-6);
  EXPECT_LT(p.backed_off_m, 2.1e-6);
  EXPECT_LE(p.slave_time_s, at_cancel_s + 2e-3) << "stopped at the tick under way";
}

TEST(CalibrationWorker, ADoneRunMatchesTheCommandsCodeAndABadSlaveFails) {
  const physics::Params params = thesis_set();
  app::SlaveOptions slave;
  slave.slave = "comedi:sim";
  CalibrationWorker w;
  ASSERT_TRUE(w.start(app::CalibrationKind::deflection, slave, params, app::default_calibration_settings(params)));
  const CalibrationWorker::Progress p = finished(w);
  ASSERT_EQ(p.state, CalibrationWorker::State::done) << p.message;
  ASSERT_NE(w.outcome(), nullptr);
  // The command's path on its own slave: the same procedure, the same seeds, the same S.
  auto direct = app::open_calibration_slave(slave, params, app::CalibrationKind::deflection);
  const app::CalibrationOutcome o =
      app::run_calibration(app::CalibrationKind::deflection, *direct, params, app::default_calibration_settings(params));
  EXPECT_EQ(w.outcome()->deflection->S_m_per_V, o.deflection->S_m_per_V);
  // thesis-daq-sim.json's S is the set's 33 nm/V: within 2 % (the tolerance).
  EXPECT_NEAR(o.deflection->S_m_per_V, 33e-9, 0.02 * 33e-9);
  EXPECT_GT(p.slave_time_s, 0.5);

  slave.slave = "comedi:/nonexistent/rig.json";
  ASSERT_TRUE(w.start(app::CalibrationKind::stage, slave, params, app::default_calibration_settings(params)));
  const CalibrationWorker::Progress bad = finished(w);
  EXPECT_EQ(bad.state, CalibrationWorker::State::failed);
  EXPECT_NE(bad.message.find("/nonexistent/rig.json"), std::string::npos) << bad.message;
}
