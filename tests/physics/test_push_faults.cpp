// Issue 17: with the particle's mass and a frictional contact LCP per step
// (physics/pushing/push_simulator.hpp), every configuration has a solution.
// Every preset, every named set (docs/pushing.md Sec. 6) and every sweep
// point of Figs. 7.16-7.19 (Sec. 7) runs with 0 faults, and each set shows
// the behaviour the docs say it shows (it emerges from the parameters).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "physics/core/json.hpp"
#include "physics/params/params.hpp"
#include "physics/pushing/push_run.hpp"
#include "physics/pushing/push_sets.hpp"

using namespace telenano;
using namespace telenano::physics;

namespace {

const std::string kPresets = TELENANO_SOURCE_DIR "/assets/params/";

Params load(const std::string& preset, std::string_view overrides, const std::string& extra = "") {
  std::string all(overrides);
  if (!extra.empty()) all += (all.empty() ? "" : ",") + extra;
  return load_params(kPresets + preset + ".json", all.empty() ? ParamOverrides{} : parse_overrides(all));
}

// The stepping of `telenano push` (its CLI's rows) and of its sweeps.
PushRun push(const Params& p, double distance_m, double rows) {
  PushRunOptions o;
  o.distance_m = distance_m;
  o.sample_step_m = distance_m / rows;
  o.record = false;
  return run_push(make_push_model(p), o);
}

}  // namespace

TEST(PushFaults, EveryPresetPushesWithoutFaults) {
  // Each parameter file of assets/params (the other chapters' sets too) as
  // the slave of a push: 2 um of travel, past the shear point of each.
  int presets = 0;
  for (const auto& e : std::filesystem::directory_iterator(kPresets)) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().stem().string();
    const PushRun run = push(load(name, ""), 2e-6, 4000);
    EXPECT_EQ(run.final_state.faults, 0) << name;
    EXPECT_NE(run.final_state.shear, ShearKind::none) << name << ": the particle never gave way";
    ++presets;
  }
  EXPECT_GE(presets, 5);
}

TEST(PushFaults, EverySetRunsTheElevenMicrometrePushWithoutFaults) {
  // Sec. 7.6.3's 11 um at 1 um/s; the behaviour is read from the simulated
  // motion (PushMotion), not scripted.
  for (const PushSet& s : push_sets()) {
    const PushRun run = push(load(std::string(kPushPreset), s.overrides), 11e-6, 4000);
    EXPECT_EQ(run.final_state.faults, 0) << s.name;
    EXPECT_EQ(push_behaviour_name(run.motion.behaviour), s.behaviour) << s.name;
  }
}

TEST(PushFaults, EverySweepPointOfFigs716To719RunsWithoutFaults) {
  // The sweeps of docs/pushing.md Sec. 7 point by point, as `push --sweep`
  // runs them (2000 rows). The mu_as^s point at 0.21 faulted with the
  // quasi-static solver of before.
  int points = 0;
  for (const PushSweep& w : push_sweeps()) {
    const PushSet* set = find_push_set(w.set);
    ASSERT_NE(set, nullptr) << w.set;
    for (int i = 0; i < w.points; ++i) {
      const double v = push_sweep_value(w, i);
      std::string extra = std::string(w.key) + "=" + json::format_number(v);
      if (!w.extra.empty()) extra += "," + std::string(w.extra);
      const PushRun run = push(load(std::string(kPushPreset), set->overrides, extra), w.distance_m, 2000);
      EXPECT_EQ(run.final_state.faults, 0) << w.key << " = " << v;
      ++points;
    }
  }
  EXPECT_EQ(points, 11 + 13 + 10 + 8);
}

TEST(PushFaults, TheDirectionSweepRunsWithoutFaultsForTheQuasiStaticSets) {
  // `push --sweep push_direction_deg=0:90:7` (11 um, 2000 rows) for the
  // preset, the sliding and the rolling set: 3-D pushes from 15 deg on.
  // Before the Lemke cover was put in natural units and started from the
  // previous basis (physics/numerics/mlcp.cpp), the preset faulted at
  // every point off the axis (301400 held steps at 15 deg). The stick-slip
  // set's 3-D slip events and the other chapters' presets off the axis
  // still fault (docs/pushing.md Sec. 12): not in this test.
  int points = 0;
  for (const std::string_view name : {"thesis-7.5.4", "sliding", "rolling"}) {
    const PushSet* set = find_push_set(name);
    ASSERT_NE(set, nullptr) << name;
    for (int i = 0; i < 7; ++i) {
      const double phi = 15.0 * i;
      const PushRun run = push(load(std::string(kPushPreset), set->overrides,
                                    "push_direction_deg=" + json::format_number(phi)),
                               11e-6, 2000);
      EXPECT_EQ(run.final_state.faults, 0) << name << " at " << phi << " deg";
      EXPECT_EQ(push_behaviour_name(run.motion.behaviour), set->behaviour) << name << " at " << phi << " deg";
      ++points;
    }
  }
  EXPECT_EQ(points, 21);
}
