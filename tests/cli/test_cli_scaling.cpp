// `telenano scaling`: the JSON contract and its errors.
#include <gtest/gtest.h>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
using telenano::test_cli::run_line;

TEST(CliScaling, DefaultsAreSection511) {
  const auto r = run_line("scaling");
  ASSERT_EQ(r.status, 0);
  const json::Value v = json::parse(r.out);
  for (const char* rule : {"structural", "surface", "heuristic"}) {
    ASSERT_TRUE(v.find("alpha_p")->find(rule)) << rule;
    ASSERT_TRUE(v.find("alpha_f")->find(rule)) << rule;
  }
  EXPECT_NEAR(v.find("alpha_p")->find("heuristic")->as_number(), 2e-5, 1e-15);
  EXPECT_NEAR(v.find("alpha_f")->find("heuristic")->as_number(), 1.125e7, 1e-3);
  EXPECT_NEAR(v.find("N_p")->as_number(), 40, 1e-9);
  EXPECT_NEAR(v.find("N_f")->as_number(), 56.65, 0.01);
  EXPECT_NEAR(v.find("master_N_p")->as_number(), 500, 1e-9);
  EXPECT_NEAR(v.find("speed_limit_m_per_s")->as_number(), 1.3178e-8, 1e-12);
}

TEST(CliScaling, OptionsChangeTheAnswer) {
  const auto r = run_line("scaling --delta-p-m 1e-9 --open-loop --bandwidth-hz 30 --feature-m 1e-9");
  ASSERT_EQ(r.status, 0);
  const json::Value v = json::parse(r.out);
  EXPECT_NEAR(v.find("N_p")->as_number(), 400, 1e-9);
  EXPECT_NEAR(v.find("N_f")->as_number(), 400, 1e-9);  // ERRATA: the open-loop figure
  EXPECT_NEAR(v.find("speed_limit_m_per_s")->as_number(), 30e-9, 1e-15);
}

// A preset supplies k_c, S, the electronics and the stage: Table 6.2's
// k_c = 40 N/m gives 10 V k_c S = 13.2 uN and 0.05 V k_c S = 66 nN of noise.
TEST(CliScaling, PresetSuppliesTheCantilever) {
  const auto r = run_line("scaling --preset thesis-table-6.2");
  ASSERT_EQ(r.status, 0);
  const json::Value v = json::parse(r.out);
  EXPECT_NEAR(v.find("details")->find("f_s_limit_N")->as_number(), 13.2e-6, 1e-12);
  EXPECT_NEAR(v.find("details")->find("force_noise_N")->as_number(), 66e-9, 1e-15);
  EXPECT_EQ(v.find("details")->find("preset")->as_string(), "thesis-table-6.2");
  EXPECT_EQ(run_line("scaling --preset no-such-preset").status, 2);
}

TEST(CliScaling, BadInputExitsTwo) {
  EXPECT_EQ(run_line("scaling --delta-max-m 1e-6").status, 2);  // beyond 10 V * S
  EXPECT_EQ(run_line("scaling --k-c-N-per-m -1").status, 2);
  EXPECT_EQ(run_line("scaling --bogus").status, 2);
  EXPECT_EQ(run_line("scaling --help").status, 0);
}
