// The task-based pipeline on a rig slave (app/tasks/slave_task_rig.hpp,
// rig_daq_world.hpp): T1-T3 through the thesis DAQ rig slave on the
// simulated board whose analog world is the virtual rig, and its safety
// (a latched fault stops the session; the retreat runs to the end).
#include <gtest/gtest.h>

#include <cmath>

#include "app/edge/assets.hpp"
#include "app/tasks/assembly_session.hpp"
#include "haptics/slaves/rig_file.hpp"
#include "physics/core/json.hpp"
#include "physics/params/params.hpp"

using namespace telenano;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

haptics::RigConfig thesis_rig() {
  const std::string path = edge::assets_dir() + "/rigs/thesis-daq-sim.json";
  return haptics::rig_from_json(json::parse_file(path), path);
}

tasks::AssemblySetup two_particles() {
  tasks::AssemblySetup setup;
  setup.params = physics::load_params(edge::preset_path("thesis-7.5.4"));
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xreal_m = spec.yreal_m = 30e-6;
  spec.xres = spec.yres = 64;
  spec.placements = {{8e-6, 12e-6, 1e-6}, {20e-6, 22e-6, 1e-6}};
  setup.sample = physics::make_sample(spec);
  setup.targets_m = {Vector2d(14e-6, 12.5e-6)};
  setup.seed = 3;
  setup.daq_rig = thesis_rig();
  return setup;
}

}  // namespace

// The frame of the tasks maps onto the slave's: a reference step of 1 um in
// x and the stage's LVDT, read back through the board, says 1 um (within
// the stage's settling and LVDT noise, 10 nm class, and one A/D code of
// 0.3 mV = 3 nm).
TEST(RigAssembly, TheTasksFrameIsTheStagesThroughTheBoard) {
  tasks::AssemblySetup setup = two_particles();
  tasks::AssemblySession session(setup);
  const Vector3d start = session.stage().read().stage_m;
  EXPECT_NEAR((start.head<2>() - session.rig().stage_true_m().head<2>()).norm(), 0, 20e-9);
  EXPECT_NEAR(start.z(), 0, 20e-9);  // the tasks' z starts at 0
  ASSERT_NE(session.slave(), nullptr);
  EXPECT_EQ(session.slave()->status().kind, "comedi");
}

// A fault the rig latches stops the session and the rig retreats: the
// deflection read on a +-1 V A/D range (the rig file says range 3) rails
// when the first contact (the tilt calibration's line) presses past 1 V.
TEST(RigAssembly, ALatchedRigFaultStopsTheSessionAndTheRetreatCompletes) {
  tasks::AssemblySetup setup = two_particles();
  setup.daq_rig->deflection.range = 3;  // +-1 V
  tasks::AssemblySession session(setup);
  const tasks::AssemblyResult r = session.run();
  EXPECT_TRUE(r.aborted);
  EXPECT_TRUE(r.slave_fault);
  EXPECT_EQ(r.report.find("plan"), nullptr);  // it stopped before the plan
  const haptics::SlaveStatus st = session.slave()->status();
  EXPECT_TRUE(st.faults & haptics::kSlaveFaultSaturation) << st.fault_message;
  EXPECT_TRUE(st.retreated);
  // The retreat took z away from the sample by the rig file's distance (2 um):
  // the apex is far above the substrate it was touching (within the stage's
  // settling, 0.2 um).
  EXPECT_GT(session.rig().tip_above_substrate_m(), setup.daq_rig->limits.retreat_distance_m - 0.2e-6);
}

// The whole pipeline on the rig slave places the particle as the in-process
// run does: both within 150 nm of the target (the tolerance of
// tests/cli/test_assemble_cli.cpp: detection, calibration, H_xy), and
// within 100 nm of each other (the board adds 3 nm codes and its 10 us
// conversions; the rest is the same physics and seeds). The soft limit was
// set from T1's contact.
TEST(RigAssembly, ThePipelineOnTheRigSlavePlacesTheParticleAsInProcess) {
  tasks::AssemblySetup setup = two_particles();
  tasks::AssemblySession rig_session(setup);
  const tasks::AssemblyResult on_rig = rig_session.run();
  setup.daq_rig.reset();
  tasks::AssemblySession sim_session(setup);
  const tasks::AssemblyResult in_process = sim_session.run();
  ASSERT_TRUE(on_rig.feasible && in_process.feasible);
  EXPECT_FALSE(on_rig.aborted);
  ASSERT_EQ(on_rig.final_error_m.size(), 1u);
  ASSERT_EQ(in_process.final_error_m.size(), 1u);
  EXPECT_LT(on_rig.final_error_m[0], 150e-9);
  EXPECT_LT(in_process.final_error_m[0], 150e-9);
  EXPECT_LT(std::abs(on_rig.final_error_m[0] - in_process.final_error_m[0]), 100e-9);
  const haptics::SlaveStatus st = rig_session.slave()->status();
  EXPECT_EQ(st.faults, 0u) << st.fault_message;
  EXPECT_TRUE(std::isfinite(st.soft_limit_z_m));
  EXPECT_NEAR(st.io_rate_hz, 1000, 1);  // one A/D read per 1 ms tick
  // The particle never touched stays where it was.
  EXPECT_NEAR((rig_session.rig().particles()[1].center_m - Vector2d(20e-6, 22e-6)).norm(), 0, 1e-12);
}
