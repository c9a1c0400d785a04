// `telenano forces` and `telenano contact` through the built binary: the
// CSV columns and JSON keys of the contract, values that follow from the
// preset, overrides, and refusals (exit 2, one line on stderr).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
namespace fs = std::filesystem;

namespace {

using test_cli::Result;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

class ForcesContactCli : public test_cli::FolderTest {
 protected:
  json::Value run_json(const std::string& args) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return json::parse(r.out, args);
  }
};

constexpr double pi = std::numbers::pi;

}  // namespace

TEST_F(ForcesContactCli, ForcesCsvColumnsAndHysteresis) {
  const Result a = run("forces --preset thesis-6.3.4 --h-m 5e-9,11e-9,200e-9");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto rows = csv_rows(a.out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(a.out.substr(0, a.out.find('\n')), "h_m,F_vdw_N,F_cap_N,F_el_N,F_total_N");
  // Inside L_l = 10 nm the full meniscus force -4 pi gamma_L R (ERRATA Eq. 6.5).
  EXPECT_NEAR(std::stod(rows[1][2]), -4 * pi * 0.072 * 30e-9, 1e-15);
  EXPECT_EQ(std::stod(rows[2][2]), 0.0);  // 11 nm on approach: no meniscus yet
  for (int c = 1; c <= 4; ++c) EXPECT_EQ(std::stod(rows[3][c]), 0.0);  // beyond the 100 nm cut-off
  const double sum = std::stod(rows[1][1]) + std::stod(rows[1][2]) + std::stod(rows[1][3]);
  EXPECT_NEAR(std::stod(rows[1][4]), sum, 1e-12 * std::abs(sum));
  // On retraction the meniscus still holds at 11 nm (breaks at 2e + 2 r1 = 12.12 nm).
  const auto retract = csv_rows(run("forces --preset thesis-6.3.4 --phase retract --h-m 11e-9").out);
  ASSERT_EQ(retract.size(), 2u);
  EXPECT_LT(std::stod(retract[1][2]), -1e-9);
  // Default grid: a0 to 30 nm in 0.1 nm steps.
  EXPECT_GT(csv_rows(run("forces --preset thesis-6.3.4").out).size(), 250u);
}

TEST_F(ForcesContactCli, ForcesOverridesAndRefusals) {
  const auto big = csv_rows(run("forces --preset thesis-6.3.4 --set tip_radius_m=60e-9 --h-m 5e-9").out);
  ASSERT_EQ(big.size(), 2u);
  EXPECT_NEAR(std::stod(big[1][2]), -4 * pi * 0.072 * 60e-9, 1e-15);
  expect_refused("forces --preset thesis-6.3.4 --set tip_radius_m=-1", "tip_radius_m");
  expect_refused("forces --preset no-such-preset", "thesis-6.3.4");  // lists the presets
  expect_refused("forces --preset thesis-6.3.4 --phase sideways", "approach|retract");
  expect_refused("forces --preset thesis-6.3.4 --h-m 1e-9,x", "--h-m");
  expect_refused("forces", "--preset");
  fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"source": "t", "values": {"tip_radius_m": 1}})";
  expect_refused("forces --params bad.json", "bad.json");
  EXPECT_EQ(run("forces --help").status, 0);
}

TEST_F(ForcesContactCli, ContactJsonHasExactlyTheContractKeys) {
  const json::Value v = run_json("contact --preset thesis-si-si --model md");
  std::vector<std::string> keys;
  for (const auto& [k, x] : v.as_object()) keys.push_back(k);
  const std::vector<std::string> expected = {"model",           "reduced_modulus_Pa",          "K_Pa",
                                             "tabor_mu",        "maugis_lambda",               "pulloff_N",
                                             "contact_radius_at_pulloff_m", "contact_radius_zero_load_m",
                                             "penetration_at_pulloff_m"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(v.find("model")->as_string(), "md");
  EXPECT_NEAR(v.find("maugis_lambda")->as_number(), 0.3291, 1e-4);  // from the inputs, not the printed 0.367
  EXPECT_NEAR(v.find("K_Pa")->as_number(), 4 * v.find("reduced_modulus_Pa")->as_number() / 3, 1);
  const double piwR = pi * 0.144 * 30e-9;
  EXPECT_LT(v.find("pulloff_N")->as_number(), -1.5 * piwR);
  EXPECT_GT(v.find("pulloff_N")->as_number(), -2.0 * piwR);
}

TEST_F(ForcesContactCli, ContactNamedOptionsWithAndWithoutPreset) {
  const std::string materials = "--radius-m 30e-9 --E1-Pa 110e9 --nu1 0.27 --E2-Pa 110e9 --nu2 0.27 --work-J-per-m2 0.144";
  const double piwR = pi * 0.144 * 30e-9;
  EXPECT_NEAR(run_json("contact --model jkr " + materials).find("pulloff_N")->as_number(), -1.5 * piwR, 1e-12 * piwR);
  EXPECT_NEAR(run_json("contact --model dmt " + materials).find("pulloff_N")->as_number(), -2.0 * piwR, 1e-12 * piwR);
  EXPECT_EQ(run_json("contact --model hertz " + materials).find("pulloff_N")->as_number(), 0.0);
  // Same as the preset's MD result.
  EXPECT_NEAR(run_json("contact --model md " + materials + " --z0-m 1.98e-10").find("pulloff_N")->as_number(),
              run_json("contact --preset thesis-si-si --model md").find("pulloff_N")->as_number(), 1e-20);
  // A named option overrides the preset (DMT pull-off scales with R).
  EXPECT_NEAR(run_json("contact --preset thesis-si-si --model dmt --radius-m 60e-9").find("pulloff_N")->as_number(),
              -4.0 * piwR, 1e-12 * piwR);
  expect_refused("contact --model md --radius-m 30e-9 --E1-Pa 110e9 --nu1 0.27 --nu2 0.27 --E2-Pa 110e9",
                 "--work-J-per-m2");
  expect_refused("contact --model md " + materials + " --nu1 0.7", "tip_poisson_ratio");
  expect_refused("contact --model fem " + materials, "hertz|dmt|jkr|md");
  expect_refused("contact " + materials, "--model");
}

TEST_F(ForcesContactCli, ContactTableIsTheCurve) {
  const Result r = run("contact --preset thesis-si-si --model jkr --table --points 11");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "a_m,P_N,delta_m");
  const double K = 4.0 / 3.0 * 110e9 / (2 * (1 - 0.27 * 0.27)), R = 30e-9, w = 0.144;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double a = std::stod(rows[i][0]), P = std::stod(rows[i][1]);
    EXPECT_NEAR(P, K * a * a * a / R - std::sqrt(6 * pi * w * K * a * a * a), 1e-12 + 1e-9 * std::abs(P));
  }
  EXPECT_EQ(std::stod(rows[1][0]), 0.0);
}
