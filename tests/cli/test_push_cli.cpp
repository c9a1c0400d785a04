// `telenano push` and `telenano tribology` through the built binary: the
// options, JSON keys and CSV columns of the contract (issue 7), validation
// (exit 2, one line on stderr) and the round trip push -> tribology.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;

namespace {

using test_cli::Result;

class PushCli : public test_cli::FolderTest {
 protected:
  std::vector<std::string> lines(const std::string& file) {
    std::vector<std::string> out;
    std::stringstream ss(test_cli::slurp(dir_ / file));
    std::string l;
    while (std::getline(ss, l)) out.push_back(l);
    return out;
  }
};

const char* kSliding =
    "--set friction_static_tip_particle=0.8,friction_kinetic_tip_particle=0.8,"
    "friction_static_particle_substrate=0.1,friction_kinetic_particle_substrate=0.07";

}  // namespace

TEST_F(PushCli, PushWritesHistoriesAndTheContractSummary) {
  const Result r = run("push --preset thesis-7.5.4 --distance-m 1e-6 --speed-m-per-s 1e-6 --rows 500 -o push.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  for (const char* key : {"shear_point_m", "zeta_z_peak_m", "behaviour", "mu_s_estimate", "contact_radius_m",
                          "final_particle_xy_m", "conditions"})
    EXPECT_NE(j.find(key), nullptr) << key;
  // The preset's tip (mu_ta^s = 0.3 < tau(30 deg)) cannot hold the moment: it rolls.
  EXPECT_EQ(j.find("behaviour")->as_string(), "rolling");
  EXPECT_GT(j.find("shear_point_m")->as_number(), 0.0);
  const auto& xy = j.find("final_particle_xy_m")->as_array();
  ASSERT_EQ(xy.size(), 2u);
  EXPECT_NEAR(xy[1].as_number(), 1e-6, 50e-9);
  const json::Value& cond = *j.find("conditions");
  for (const char* c : {"7.1_no_lift", "7.1_no_drag", "7.2_shear_reachable", "7.6", "7.7", "7.10"}) {
    ASSERT_NE(cond.find(c), nullptr) << c;
    EXPECT_TRUE(cond.find(c)->find("holds")->is_bool()) << c;
    EXPECT_TRUE(cond.find(c)->find("why")->is_string()) << c;
  }
  EXPECT_NEAR(cond.find("7.10")->find("rhs")->as_number(), 3.7546, 1e-3);  // not the printed 3.45
  const auto csv = lines("push.csv");
  ASSERT_EQ(csv.size(), 502u);  // header + 501 rows (t = 0 and 500 steps)
  EXPECT_EQ(csv[0],
            "t_s,stage_m,zeta_y_m,zeta_z_m,particle_y_m,particle_z_m,theta_rad,beta_tilde_rad,pushed_m,tip_normal_N,"
            "tip_friction_N,substrate_load_N,substrate_friction_N,rolling_moment_N_m,substrate_slipping,tip_slipping,"
            "rolling_slipping,zeta_lateral_m,particle_lateral_m");
}

TEST_F(PushCli, SlidingPushAndItsTribologyRoundTrip) {
  const Result r = run(std::string("push --preset thesis-7.5.4 ") + kSliding + " --distance-m 1e-6 --rows 2000 -o push.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("behaviour")->as_string(), "sliding");
  EXPECT_NEAR(j.find("mu_s_estimate")->as_number(), 0.1, 0.005);
  const Result t = run(std::string("tribology push.csv --preset thesis-7.5.4 ") + kSliding);
  ASSERT_EQ(t.status, 0) << t.err;
  const json::Value k = json::parse(t.out);
  for (const char* key : {"peaks", "mu_s_estimate", "shear_force_N", "contact_radius_m", "behaviour"})
    EXPECT_NE(k.find(key), nullptr) << key;
  EXPECT_EQ(k.find("behaviour")->as_string(), "sliding");
  EXPECT_GE(k.find("peaks")->as_array().size(), 1u);
  EXPECT_NEAR(k.find("mu_s_estimate")->as_number(), 0.1, 0.005);
  // a* = sqrt(f*/(pi kappa)), kappa = 144 MN/m^2 (Eq. 7.20).
  const double f = k.find("shear_force_N")->as_number(), a = k.find("contact_radius_m")->as_number();
  EXPECT_NEAR(a, std::sqrt(f / (3.141592653589793 * 144e6)), 1e-3 * a);
}

TEST_F(PushCli, SweepWritesOneRowPerValue) {
  const Result r = run("push --preset thesis-7.5.4 --distance-m 2e-7 --sweep cantilever_tilt_deg=5:25:3 -o sweep.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto csv = lines("sweep.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0], "cantilever_tilt_deg,particle_y_m,zeta_z_m,zeta_y_m,zeta_z_peak_m,shear_point_m,pushed_m,behaviour,faults");
  EXPECT_EQ(csv[2].substr(0, 3), "15,");
}

TEST_F(PushCli, BadInputIsRefusedWithOneLine) {
  expect_refused("push --preset thesis-7.5.4 --distance-m 1e-7", "-o push.csv");
  expect_refused("push --preset thesis-7.5.4 --set friction_static_particle_substrate=20 -o p.csv",
                 "friction_static_particle_substrate");
  expect_refused("push --preset thesis-7.5.4 --speed-m-per-s -1 -o p.csv", "push_speed_m_per_s");
  expect_refused("push --preset thesis-7.5.4 --sweep nonsense=1:2:3 -o p.csv", "nonsense");
  expect_refused("push --preset thesis-7.5.4 --set friction_kinetic_particle_substrate=0.5 -o p.csv", "kinetic");
  expect_refused("tribology missing.csv", "missing.csv");
  {
    std::ofstream(dir_ / "bad.csv") << "t_s,zeta_m\n0,1\n1,2\n2,3\n";
    expect_refused("tribology bad.csv", "zeta_z_m");
  }
  {
    std::ofstream(dir_ / "text.csv") << "t_s,zeta_z_m\n0,1\n1,x\n2,3\n";
    expect_refused("tribology text.csv", "row 3");
  }
  EXPECT_EQ(run("push --help").status, 0);
  EXPECT_EQ(run("tribology --help").status, 0);
}

// --record (issue 17): the push as a session recording, mode "push", its
// particle track in the replay CSV equal to the live run's history.
TEST_F(PushCli, RecordedPushIsReplayedWithTheLiveTrack) {
  for (const char* phi : {"0", "180"}) {
    const std::string base = std::string("p") + phi;
    const Result r = run(std::string("push --preset thesis-7.5.4 --distance-m 0.3e-6 --rows 200 --direction-deg ") +
                         phi + " -o " + base + ".csv --record " + base + ".tnrec");
    ASSERT_EQ(r.status, 0) << r.err;
    const Result rp = run("replay " + base + ".tnrec -o " + base + "-replay.csv");
    ASSERT_EQ(rp.status, 0) << rp.err;
    const json::Value j = json::parse(rp.out);
    EXPECT_EQ(j.find("mode")->as_string(), "push");
    EXPECT_EQ(j.find("particles")->as_number(), 1);
    EXPECT_EQ(j.find("samples")->as_number(), 201);
    EXPECT_TRUE(j.find("complete")->as_bool());
    const auto live = lines(base + ".csv"), replay = lines(base + "-replay.csv");
    ASSERT_EQ(live.size(), replay.size());
    auto cells = [](const std::string& line) {
      std::vector<std::string> out;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) out.push_back(c);
      return out;
    };
    auto column = [&](const std::vector<std::string>& header, const std::string& name) {
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
      ADD_FAILURE() << name;
      return std::size_t(0);
    };
    const auto lh = cells(live[0]), rh = cells(replay[0]);
    const std::size_t pushed = column(lh, "pushed_m"), theta = column(lh, "theta_rad"), t = column(lh, "t_s");
    const std::size_t px = column(rh, "p0_x_m"), py = column(rh, "p0_y_m"), pa = column(rh, "p0_angle_rad"),
                      ps = column(rh, "p0_state"), rt = column(rh, "t_s");
    EXPECT_EQ(rh.back(), "p0_F_y_N");
    for (std::size_t k = 1; k < live.size(); ++k) {
      const auto l = cells(live[k]), p = cells(replay[k]);
      ASSERT_EQ(p.size(), rh.size()) << k;
      EXPECT_EQ(p[rt], l[t]) << k;
      EXPECT_EQ(p[pa], l[theta]) << k;  // the same double, the same text
      const int state = std::stoi(p[ps]);
      EXPECT_TRUE(state >= 1 && state <= 3) << k;  // in contact all along
      if (std::string(phi) == "0") {
        EXPECT_EQ(p[py], l[pushed]) << k;  // the push along +y: exactly the live pushed_m
      } else {
        // phi = 180: toward the base, along -y on the sample (beam toward -y), to round-off.
        EXPECT_NEAR(std::stod(p[py]), -std::stod(l[pushed]), 1e-15 + 1e-12 * std::abs(std::stod(l[pushed]))) << k;
        EXPECT_LT(std::abs(std::stod(p[px])), 1e-15) << k;
      }
    }
  }
  expect_refused("push --preset thesis-7.5.4 --distance-m 0.1e-6 -o x.csv --record /proc/x.tnrec", "/proc/x.tnrec");
}
