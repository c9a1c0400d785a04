// Issue 17: with the particle's mass and a frictional contact LCP per step
// (physics/pushing/push_simulator.hpp), every configuration has a solution.
// Every preset, every named set (docs/pushing.md Sec. 6) and every sweep
// point of Figs. 7.16-7.19 (Sec. 7) runs with 0 faults, and each set shows
// the behaviour the docs say it shows (it emerges from the parameters).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "physics/core/json.hpp"
#include "physics/numerics/mlcp.hpp"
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
  // every point off the axis (301400 held steps at 15 deg).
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

namespace {

// A step's LCP as the simulator built it, dumped where no Lemke start
// verified (tests/physics/data/push_lcp_*.txt): a header "nf n h theta
// in_event", then A (nf x nf), B (nf x n), C (n x nf), D (n x n), a, b,
// z_unit, w_unit, and the previous step's status and basis (one 0/1 a
// variable).
bool load_step_lcp(const std::string& name, MlcpProblem& p, MlcpSolution& previous) {
  std::ifstream in(TELENANO_SOURCE_DIR "/tests/physics/data/" + name);
  double h = 0, theta = 0;
  int in_event = 0, status = 0;
  in >> p.nf >> p.n >> h >> theta >> in_event;
  if (!in || p.nf < 1 || p.nf > kMlcpMaxFree || p.n < 1 || p.n > kLcpMaxSize) return false;
  for (int i = 0; i < p.nf; ++i)
    for (int j = 0; j < p.nf; ++j) in >> p.A(i, j);
  for (int i = 0; i < p.nf; ++i)
    for (int j = 0; j < p.n; ++j) in >> p.B(i, j);
  for (int i = 0; i < p.n; ++i)
    for (int j = 0; j < p.nf; ++j) in >> p.C(i, j);
  for (int i = 0; i < p.n; ++i)
    for (int j = 0; j < p.n; ++j) in >> p.D(i, j);
  for (int i = 0; i < p.nf; ++i) in >> p.a[std::size_t(i)];
  for (auto* v : {&p.b, &p.z_unit, &p.w_unit})
    for (int i = 0; i < p.n; ++i) in >> (*v)[std::size_t(i)];
  std::string bits;
  in >> status >> bits;
  if (!in || int(bits.size()) != p.n) return false;
  previous.lcp.status = LcpStatus(status);
  for (int i = 0; i < p.n; ++i) previous.lcp.z_basic[std::size_t(i)] = bits[std::size_t(i)] == '1';
  return true;
}

}  // namespace

TEST(PushFaults, TheRegularisedLcpSolvesTheStepsNoLemkeStartVerified) {
  // Four 3-D steps that faulted before the regularised fallback
  // (docs/pushing.md Sec. 2): slip events of the stick-slip set at 15 and
  // 45 deg (the tip contact opening in the slip), and a quasi-static step
  // of thesis-6.3.4 at 45 deg. Lemke's path met singular bases or a ray
  // from every start; on M + eps L (strictly copositive) a basis verifies.
  for (const char* name : {"push_lcp_stick_slip_15deg_a.txt", "push_lcp_stick_slip_15deg_b.txt",
                           "push_lcp_stick_slip_45deg.txt", "push_lcp_thesis_6_3_4_45deg.txt"}) {
    MlcpProblem p;
    MlcpSolution previous, plain, s;
    ASSERT_TRUE(load_step_lcp(name, p, previous)) << name;
    solve_mlcp(p, plain, &previous);
    EXPECT_FALSE(plain.lcp.status == LcpStatus::solved && plain.refined) << name << ": the case this replays";
    const double eps = solve_mlcp_regularised(p, s, &previous);
    ASSERT_GT(eps, 0.0) << name;
    EXPECT_EQ(s.lcp.status, LcpStatus::solved) << name;
    EXPECT_TRUE(s.refined) << name;
    // The basis verifies again on the regularised problem on its own.
    MlcpSolution again;
    EXPECT_TRUE(solve_mlcp_basis(p, s.lcp.z_basic, again)) << name;
    // What the regularisation changed in row i: eps z_i / z_unit_i of the
    // row's unit. An impulse variable (z_unit the impulse unit, below
    // w_unit, a velocity) gives a creep of its velocity row: below the
    // simulator's slip tolerance, 1e-6 of the stage speed. A slack (a
    // sliding speed, mm/s in a slip against the unit V = 1 um/s) raises
    // its cone's friction limit by eps lambda / V of the attraction's
    // impulse: below 1e-4 of it (mu_as^k = 0.05 of it is the limit).
    for (int i = 0; i < p.n; ++i) {
      const bool impulse = p.z_unit[std::size_t(i)] < p.w_unit[std::size_t(i)];
      EXPECT_LT(eps * s.lcp.z[std::size_t(i)] / p.z_unit[std::size_t(i)], impulse ? 1e-6 : 1e-4)
          << name << " row " << i;
    }
  }
}

TEST(PushFaults, TheStickSlipSetRunsTheDirectionSweepWithoutFaults) {
  // The sweep `push_direction_deg=0:90:7` of the stick-slip set (11 um,
  // 2000 rows). Before the regularised fallback: 4 faults at 15 deg, 13 at
  // 30, 52629 at 60 and no end at 45 deg. Stick-slip still emerges.
  const PushSet* set = find_push_set("stick-slip");
  ASSERT_NE(set, nullptr);
  for (int i = 0; i < 7; ++i) {
    const double phi = 15.0 * i;
    const PushRun run =
        push(load(std::string(kPushPreset), set->overrides, "push_direction_deg=" + json::format_number(phi)), 11e-6,
             2000);
    EXPECT_EQ(run.final_state.faults, 0) << phi << " deg";
    EXPECT_EQ(push_behaviour_name(run.motion.behaviour), set->behaviour) << phi << " deg";
  }
}

TEST(PushFaults, EveryPresetPushesWithoutFaultsInEveryDirection) {
  // Each parameter file of assets/params pushed 2 um at 15, 30, ..., 90 deg
  // (0 deg: EveryPresetPushesWithoutFaults). thesis-6.3.4 at 45 deg did not
  // finish 2 um in 60 s before the regularised fallback.
  for (const auto& e : std::filesystem::directory_iterator(kPresets)) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().stem().string();
    for (int i = 1; i < 7; ++i) {
      const double phi = 15.0 * i;
      const PushRun run = push(load(name, "", "push_direction_deg=" + json::format_number(phi)), 2e-6, 2000);
      EXPECT_EQ(run.final_state.faults, 0) << name << " at " << phi << " deg";
      EXPECT_NE(run.final_state.shear, ShearKind::none) << name << " at " << phi << " deg: never gave way";
    }
  }
}
