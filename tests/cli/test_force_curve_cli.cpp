// `telenano force-curve` and `telenano stage-step` through the built binary:
// the CSV columns and JSON keys of the contract, command-line overrides, and
// bad input (exit 2 with one line on stderr).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;

namespace {

using test_cli::Result;

class ForceCurveCli : public test_cli::FolderTest {};

}  // namespace

TEST_F(ForceCurveCli, WritesTheContractCsvAndJson) {
  const Result r = run("force-curve --preset thesis-si-si --model jkr -o curve.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value v = json::parse(r.out);
  for (const char* key : {"jump_in_z_m", "pulloff_N", "contact_slope_N_per_m", "hysteresis_J"})
    ASSERT_NE(v.find(key), nullptr) << key;
  EXPECT_GT(v.find("jump_in_z_m")->as_number(), 0.0);
  EXPECT_LT(v.find("pulloff_N")->as_number(), 0.0);
  EXPECT_GT(v.find("contact_slope_N_per_m")->as_number(), 0.0);
  EXPECT_GT(v.find("hysteresis_J")->as_number(), 0.0);

  std::ifstream csv(dir_ / "curve.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_s,z_m,h_m,zeta_m,F_N,phase");
  int rows = 0, approach = 0, retract = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.ends_with(",approach")) ++approach;
    if (line.ends_with(",retract")) ++retract;
  }
  EXPECT_EQ(rows, approach + retract);
  EXPECT_GT(approach, 100);
  EXPECT_GT(retract, 100);
  EXPECT_EQ(static_cast<double>(rows), v.find("points")->as_number());
}

TEST_F(ForceCurveCli, CommandLineValuesOverrideThePreset) {
  const Result a = run("force-curve --preset thesis-table-6.2 --model dmt --max-load-N 20e-9 -o a.csv");
  const Result b = run("force-curve --preset thesis-table-6.2 --model dmt --max-load-N 20e-9 --set cantilever_stiffness_N_per_m=10 -o b.csv");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json::Value va = json::parse(a.out), vb = json::parse(b.out);
  EXPECT_NEAR(va.find("max_load_N")->as_number(), 20e-9, 0.5e-9);
  // A softer cantilever jumps in from further out and unloads less steeply.
  EXPECT_GT(vb.find("jump_in_z_m")->as_number(), va.find("jump_in_z_m")->as_number());
  EXPECT_LT(vb.find("contact_slope_N_per_m")->as_number(), va.find("contact_slope_N_per_m")->as_number());
}

TEST_F(ForceCurveCli, DynamicModeAgreesWithQuasiStatic) {
  const Result q = run("force-curve --preset thesis-table-6.2 --model md --max-load-N 20e-9 -o q.csv");
  const Result d = run("force-curve --preset thesis-table-6.2 --model md --max-load-N 20e-9 --mode dynamic -o d.csv");
  ASSERT_EQ(q.status, 0) << q.err;
  ASSERT_EQ(d.status, 0) << d.err;
  const json::Value vq = json::parse(q.out), vd = json::parse(d.out);
  EXPECT_EQ(vd.find("mode")->as_string(), "dynamic");
  const double pq = vq.find("pulloff_N")->as_number(), pd = vd.find("pulloff_N")->as_number();
  EXPECT_NEAR(pd, pq, 0.02 * std::abs(pq));
}

TEST_F(ForceCurveCli, BadInputExitsTwoWithOneLine) {
  for (const char* args : {"force-curve --preset thesis-si-si --model nope -o c.csv", "force-curve --preset thesis-si-si --model md",
                           "force-curve --preset no-such-preset --model md -o c.csv",
                           "force-curve --preset thesis-si-si --model md --speed-m-per-s -1 -o c.csv",
                           "force-curve --preset thesis-si-si --model md --mode fast -o c.csv",
                           "force-curve --preset thesis-si-si --model md -o /no/such/dir/c.csv",
                           "stage-step --preset thesis-6.7.1 --axis w -o s.csv", "stage-step --preset thesis-6.7.1"}) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  EXPECT_EQ(run("force-curve --help").status, 0);
  EXPECT_EQ(run("stage-step --help").status, 0);
}

TEST_F(ForceCurveCli, StageStepSettlesNearTheThesisTime) {
  // Fig. 3.17: a 0.5 um x step settles in about 25 ms (noise on).
  const Result r = run("stage-step --preset thesis-6.7.1 --axis x -o step.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value v = json::parse(r.out);
  EXPECT_NEAR(v.find("settling_time_s")->as_number(), 25e-3, 0.15 * 25e-3);
  EXPECT_NEAR(v.find("measured_pp_m")->as_number(), 20e-9, 10e-9 + 1e-12);
  std::ifstream csv(dir_ / "step.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_s,reference_m,position_m,measured_m");
}
