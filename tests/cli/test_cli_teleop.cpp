// `telenano teleop`: the CSV and JSON contract of issue 5.
#include <gtest/gtest.h>

#include <fstream>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
using telenano::test_cli::run_line;

TEST(CliTeleop, LogColumnsAndSummaryKeys) {
  const std::string log = ::testing::TempDir() + "teleop_mica.csv";
  const auto r = run_line("teleop --scenario touch-mica --controller vi --duration-s 2.5 -o " + log);
  ASSERT_EQ(r.status, 0);
  std::ifstream in(log);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,x_m_m,F_m_N,x_s_m,F_s_N,alpha_p_x_m_m,alpha_f_F_s_N,tau_m,fault");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 2500);
  const json::Value v = json::parse(r.out);
  for (const char* key : {"contact_time_s", "rms_position_error_m", "rms_force_error_N", "steady_force_ratio",
                          "steady_position_ratio", "max_F_m_N", "faults", "loop"})
    EXPECT_TRUE(v.find(key)) << key;
  for (const char* key : {"rate_hz", "deadline_misses", "p99_period_error_s", "median_compute_s"})
    EXPECT_TRUE(v.find("loop")->find(key)) << key;
  EXPECT_TRUE(v.find("contact_time_s")->is_number());
}

TEST(CliTeleop, OperatorFromCsvAndRealtime) {
  const std::string op = ::testing::TempDir() + "operator.csv";
  std::ofstream(op) << "t_s,F_N\n0,0\n0.1,1\n0.3,1\n";
  const auto r = run_line("teleop --scenario touch-si --operator " + op + " --duration-s 0.3 --realtime --rate-hz 500");
  ASSERT_EQ(r.status, 0);
  const json::Value v = json::parse(r.out);
  EXPECT_EQ(v.find("loop")->find("rate_hz")->as_number(), 500);
  const std::string sched = v.find("loop")->find("scheduling")->as_string();
  EXPECT_TRUE(sched.rfind("SCHED_", 0) == 0) << sched;
}

TEST(CliTeleop, BadInputExitsTwo) {
  EXPECT_EQ(run_line("teleop --scenario touch-gold").status, 2);
  EXPECT_EQ(run_line("teleop").status, 2);
  EXPECT_EQ(run_line("teleop --scenario touch-si --controller pid").status, 2);
  EXPECT_EQ(run_line("teleop --scenario touch-si --operator builtin:wiggle").status, 2);
  EXPECT_EQ(run_line("teleop --scenario touch-si --operator /no/such/file.csv").status, 2);
  EXPECT_EQ(run_line("teleop --scenario touch-si --rate-hz 50").status, 2);
  EXPECT_EQ(run_line("teleop --scenario touch-si --set tip_radius_m=-1").status, 2);
  EXPECT_EQ(run_line("teleop --help").status, 0);
}
