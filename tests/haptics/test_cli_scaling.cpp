// `telenano scaling`: the JSON contract and its errors.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "physics/json.hpp"

using namespace telenano;
using telenano::haptics::testing::run_cli;

TEST(CliScaling, DefaultsAreSection511) {
  const auto r = run_cli("scaling");
  ASSERT_EQ(r.rc, 0);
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
  const auto r = run_cli("scaling --delta-p-m 1e-9 --open-loop --bandwidth-hz 30 --feature-m 1e-9");
  ASSERT_EQ(r.rc, 0);
  const json::Value v = json::parse(r.out);
  EXPECT_NEAR(v.find("N_p")->as_number(), 400, 1e-9);
  EXPECT_NEAR(v.find("N_f")->as_number(), 400, 1e-9);  // ERRATA: the open-loop figure
  EXPECT_NEAR(v.find("speed_limit_m_per_s")->as_number(), 30e-9, 1e-15);
}

// A preset supplies k_c, S, the electronics and the stage: Table 6.2's
// k_c = 40 N/m gives 10 V k_c S = 13.2 uN and 0.05 V k_c S = 66 nN of noise.
TEST(CliScaling, PresetSuppliesTheCantilever) {
  const auto r = run_cli("scaling --preset thesis-table-6.2");
  ASSERT_EQ(r.rc, 0);
  const json::Value v = json::parse(r.out);
  EXPECT_NEAR(v.find("details")->find("f_s_limit_N")->as_number(), 13.2e-6, 1e-12);
  EXPECT_NEAR(v.find("details")->find("force_noise_N")->as_number(), 66e-9, 1e-15);
  EXPECT_EQ(v.find("details")->find("preset")->as_string(), "thesis-table-6.2");
  EXPECT_EQ(run_cli("scaling --preset no-such-preset").rc, 2);
}

TEST(CliScaling, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("scaling --delta-max-m 1e-6").rc, 2);  // beyond 10 V * S
  EXPECT_EQ(run_cli("scaling --k-c-N-per-m -1").rc, 2);
  EXPECT_EQ(run_cli("scaling --bogus").rc, 2);
  EXPECT_EQ(run_cli("scaling --help").rc, 0);
}
