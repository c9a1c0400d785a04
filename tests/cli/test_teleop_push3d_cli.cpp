// `telenano teleop --scenario push-3d` (issue 17, "A 3-DOF master") through
// the built binary: its per-axis CSV columns and JSON keys, its recording
// replayed with mode "push-3d" and the live run's particle track, and the
// options it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;

namespace {

using test_cli::Result;

class Push3dCli : public test_cli::FolderTest {
 protected:
  std::vector<std::vector<std::string>> table(const std::string& file) {
    std::vector<std::vector<std::string>> out;
    std::stringstream ss(test_cli::slurp(dir_ / file));
    for (std::string line; std::getline(ss, line);) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      out.push_back(cells);
    }
    return out;
  }
  static std::size_t column(const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

}  // namespace

TEST_F(Push3dCli, PerAxisColumnsSummaryAndTheReplayedTrack) {
  const Result r = run("teleop --scenario push-3d --controller frs -o log.csv --record push3d.tnrec");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value v = json::parse(r.out);
  EXPECT_EQ(v.find("scenario")->as_string(), "push-3d");
  EXPECT_TRUE(v.find("contact_time_s")->is_number());
  EXPECT_TRUE(v.find("particle_contact_time_s")->is_number());
  EXPECT_GT(v.find("pushed_m")->as_number(), 1e-6);
  for (const char* key : {"force_ratios", "position_ratios", "alpha_p", "alpha_f", "max_F_m_N", "steady_windows"})
    for (const char* axis : {"x", "y", "z"}) ASSERT_TRUE(v.find(key) && v.find(key)->find(axis)) << key << axis;
  // The ratios as the scenario reports them: alpha_f within 0.5 % (haptics test).
  for (const char* axis : {"x", "y", "z"})
    EXPECT_NEAR(v.find("force_ratios")->find(axis)->as_number() / v.find("alpha_f")->find(axis)->as_number(), 1.0, 5e-3);

  const auto log = table("log.csv");
  ASSERT_EQ(log.size(), 14001u);  // header + 14 s at 1 kHz
  const std::string header = "t_s,x_m_m,y_m_m,z_m_m,F_m_x_N,F_m_y_N,F_m_z_N,x_s_m,y_s_m,z_s_m,F_s_x_N,F_s_y_N,F_s_z_N,"
                             "tau_m_x_N,tau_m_y_N,tau_m_z_N,normal_V,lateral_V,zeta_lateral_m,tip_x_m,tip_y_m,"
                             "tip_height_m,p0_x_m,p0_y_m,substrate_contact,particle_contact,fault";
  std::string joined;
  for (const auto& c : log[0]) joined += (joined.empty() ? "" : ",") + c;
  EXPECT_EQ(joined, header);

  // The replay: mode push-3d, one particle, its track the live run's, to the digit.
  const Result rp = run("replay push3d.tnrec -o replay.csv");
  ASSERT_EQ(rp.status, 0) << rp.err;
  const json::Value j = json::parse(rp.out);
  EXPECT_EQ(j.find("mode")->as_string(), "push-3d");
  EXPECT_EQ(j.find("particles")->as_number(), 1);
  EXPECT_EQ(j.find("samples")->as_number(), 14000);
  EXPECT_TRUE(j.find("complete")->as_bool());
  const auto replay = table("replay.csv");
  ASSERT_EQ(replay.size(), log.size());
  const std::size_t lx = column(log[0], "p0_x_m"), ly = column(log[0], "p0_y_m"), lt = column(log[0], "t_s"),
                    lc = column(log[0], "particle_contact");
  const std::size_t rx = column(replay[0], "p0_x_m"), ry = column(replay[0], "p0_y_m"), rt = column(replay[0], "t_s"),
                    rs = column(replay[0], "p0_state");
  std::size_t moved = 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    ASSERT_EQ(replay[k][rt], log[k][lt]) << k;
    ASSERT_EQ(replay[k][rx], log[k][lx]) << k;  // the same double, the same text
    ASSERT_EQ(replay[k][ry], log[k][ly]) << k;
    EXPECT_EQ(replay[k][rs] != "0", log[k][lc] == "1") << k;  // pushed (1-3) exactly while in contact
    moved += replay[k][rx] != replay[1][rx];
  }
  EXPECT_GT(moved, 5000u);

  // Every axis replayed as recorded: the axes block's columns (axes_<name>)
  // hold the live log's per-axis values, the same doubles (the same text),
  // on every tick; x and y move (the push), not only z.
  EXPECT_EQ(j.find("axes_frames")->as_number(), 14000);
  for (const char* name : {"x_m_m", "y_m_m", "z_m_m", "F_m_x_N", "F_m_y_N", "F_m_z_N", "x_s_m", "y_s_m", "z_s_m",
                           "F_s_x_N", "F_s_y_N", "F_s_z_N", "tau_m_x_N", "tau_m_y_N", "tau_m_z_N", "lateral_V",
                           "zeta_lateral_m"}) {
    const std::size_t l = column(log[0], name), a = column(replay[0], std::string("axes_") + name);
    std::size_t varied = 0;
    for (std::size_t k = 1; k < log.size(); ++k) {
      ASSERT_EQ(replay[k][a], log[k][l]) << name << " tick " << k;
      varied += log[k][l] != log[1][l];
    }
    EXPECT_GT(varied, 1000u) << name;
  }
}

TEST_F(Push3dCli, RefusesWhatDoesNotApply) {
  expect_refused("teleop --scenario push-3d --operator builtin:ramp -o x.csv", "--operator");
  expect_refused("teleop --scenario push-3d --slave rig-sim -o x.csv", "--slave");
  expect_refused("teleop --scenario push-3d --realtime", "--realtime");
  expect_refused("teleop --scenario push-3d --record /proc/x.tnrec", "/proc/x.tnrec");
  expect_refused("teleop --scenario push-3d --seed -1", "--seed");
}
