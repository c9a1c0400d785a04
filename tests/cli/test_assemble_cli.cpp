// `telenano assemble`: the contract (options, errors, result keys) and the
// T3 pipeline end to end on a seeded virtual sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

namespace fs = std::filesystem;
using telenano::test_cli::run;

namespace {

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("telenano-assemble-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(AssembleCli, HelpAndUsageErrors) {
  const auto help = run({"assemble", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--targets"), std::string::npos);
  const fs::path d = temp_dir();
  const std::string targets = write(d / "t.json", R"({"targets_m": [[10e-6, 10e-6]]})");
  // Missing pieces: one line on stderr, exit 2.
  auto r = run({"assemble", "--sample", "particles", "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--targets"), std::string::npos) << r.err;
  r = run({"assemble", "--targets", targets, "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  r = run({"assemble", "--sample", "grating", "--targets", targets, "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  r = run({"assemble", "--sample", "particles", "--targets", targets, "--method", "blob", "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  // Bad target files name the problem.
  const std::string bad = write(d / "bad.json", R"({"points": [[1e-6, 1e-6]]})");
  r = run({"assemble", "--sample", "particles", "--targets", bad, "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("points"), std::string::npos) << r.err;
  const std::string many = write(d / "many.json", R"({"line_m": [[5e-6, 5e-6], [25e-6, 5e-6]], "count": 9})");
  r = run({"assemble", "--sample", "particles", "--count", "2", "--targets", many, "-o", (d / "r.json").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("9 targets"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  fs::remove_all(d);
}

TEST(AssembleCli, PushesTwoParticlesIntoALineInTheRightOrder) {
  const fs::path d = temp_dir();
  // Two 1 um particles on one row and a line further along it: the near one
  // (1) must go first, or the far one's push would run into it. A third
  // particle stays where it is.
  const std::string sample = write(d / "sample.json", R"({"xreal_m": 30e-6, "yreal_m": 30e-6, "tilt_deg": [0.2, -0.1],
    "particles": [{"x_m": 7e-6, "y_m": 12e-6, "radius_m": 1e-6},
                  {"x_m": 13e-6, "y_m": 12e-6, "radius_m": 1e-6},
                  {"x_m": 8e-6, "y_m": 25e-6, "radius_m": 1e-6}]})");
  const std::string targets = write(d / "line.json", R"({"line_m": [[18e-6, 12.5e-6], [22e-6, 12.5e-6]], "count": 2})");
  const std::string out = (d / "result.json").string();
  const std::string rec = (d / "assemble.tnrec").string();
  const auto r = run({"assemble", sample, "--targets", targets, "--seed", "4", "--images", (d / "img").string(), "-o", out,
                      "--record", rec});
  ASSERT_EQ(r.status, 0) << r.err;
  const telenano::json::Value summary = telenano::json::parse(r.out);
  EXPECT_TRUE(summary.find("feasible")->as_bool());
  const telenano::json::Value res = telenano::json::parse_file(out);
  // The calibrations recover the camera and the tilt; their residuals are reported.
  const auto& fc = *res.find("frame_calibration");
  EXPECT_LT(std::abs(fc.find("phi_error_deg")->as_number()), 0.1);
  EXPECT_LT(std::abs(fc.find("gamma_error_deg")->as_number()), 0.1);
  // Scale: within 0.5 % (the closed-loop stage follows its LVDT's 0.1 %-class hysteresis).
  EXPECT_LT(std::abs(fc.find("scale_error_m_per_px")->as_number()) / 95e-9, 5e-3);
  EXPECT_GT(fc.find("rms_residual_m")->as_number(), 0.0);
  EXPECT_LT(fc.find("rms_residual_px")->as_number(), 0.2);
  EXPECT_TRUE(fc.find("mirrored")->as_bool());
  const auto& tc = *res.find("tilt_calibration");
  EXPECT_LT(std::abs(tc.find("phi_x_error_deg")->as_number()), 0.02);
  EXPECT_LT(std::abs(tc.find("phi_y_error_deg")->as_number()), 0.02);
  // The tip found within a pixel; Eq. 7.15 as printed (no rotation, no mirror) is far off.
  const auto& tip = *res.find("tip_calibration");
  EXPECT_LT(tip.find("tip_pixel_error_px")->as_number(), 1.5);
  EXPECT_GT(tip.find("eq_7_15_printed_error_px")->as_number(), 5.0);
  // T1 parked R_a above the substrate.
  EXPECT_LT(std::abs(res.find("park")->find("parking_error_m")->as_number()), 25e-9);
  // The planner moved particle 1 first.
  const auto& moves = res.find("plan")->find("moves")->as_array();
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_EQ(moves[0].find("particle")->as_number(), 1);
  // Final position errors: detection (~0.05 px = 5 nm), calibration (0.3 %
  // of a 5-9 um push), the push itself (H_xy, stage noise): well under
  // 150 nm on 1 um particles (measured ~20-60 nm).
  const auto& ps = res.find("particles")->as_array();
  ASSERT_EQ(ps.size(), 2u);
  for (const auto& p : ps) {
    EXPECT_LT(p.find("error_m")->as_number(), 150e-9);
    const auto& legs = p.find("legs")->as_array();
    ASSERT_FALSE(legs.empty());
    for (const auto& l : legs) {
      EXPECT_FALSE(l.find("failed")->as_bool());
      EXPECT_TRUE(l.find("contact_found")->as_bool());
      EXPECT_FALSE(l.find("stopped_on_saturation")->as_bool());
      // The predictive display agrees with the truth and with the image.
      EXPECT_LT(l.find("model_prediction_error_m")->as_number(), 150e-9);
      EXPECT_LT(l.find("model_vs_image_m")->as_number(), 150e-9);
    }
  }
  EXPECT_LT(res.find("max_error_m")->as_number(), 150e-9);
  // --record (issue 17): the session replays with mode "assemble", every
  // particle's track, and its last frame is where the run left them.
  {
    const std::string csv = (d / "assemble.csv").string();
    const auto rp = run({"replay", rec, "-o", csv});
    ASSERT_EQ(rp.status, 0) << rp.err;
    const telenano::json::Value j = telenano::json::parse(rp.out);
    EXPECT_EQ(j.find("mode")->as_string(), "assemble");
    EXPECT_EQ(j.find("particles")->as_number(), 3);
    EXPECT_TRUE(j.find("complete")->as_bool());
    EXPECT_GE(j.find("event_kinds")->find("task")->as_number(), 5);
    EXPECT_EQ(j.find("event_kinds")->find("plan")->as_number(), 1);
    std::ifstream in(csv);
    std::string header, line, last;
    std::getline(in, header);
    EXPECT_NE(header.find(",p0_x_m,p0_y_m,p0_angle_rad,p0_state,p0_F_x_N,p0_F_y_N,p1_x_m"), std::string::npos);
    while (std::getline(in, line)) last = line;
    std::vector<double> cells;
    std::stringstream ss(last);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c.empty() ? NAN : std::stod(c));
    const std::size_t first = std::size_t(std::count(header.begin(), header.begin() + long(header.find(",p0_x_m")), ',')) + 1;
    ASSERT_EQ(cells.size(), first + 3 * 6);
    for (const auto& p : ps) {
      const std::size_t i = std::size_t(p.find("particle")->as_number());
      const auto& final_m = p.find("final_m")->as_array();
      EXPECT_EQ(cells[first + 6 * i], final_m[0].as_number()) << i;
      EXPECT_EQ(cells[first + 6 * i + 1], final_m[1].as_number()) << i;
    }
  }
  // --images: the walk-through pictures are listed and written as PNG files.
  const auto& images = res.find("images")->as_array();
  for (const char* name : {"om-start.png", "om-detect.png", "om-plan.png", "om-predictive-1.png", "om-final.png",
                           "calibration.png", "push-deflection.png"}) {
    bool listed = false;
    for (const auto& n : images) listed = listed || n.as_string() == name;
    EXPECT_TRUE(listed) << name;
    std::ifstream png(d / "img" / name, std::ios::binary);
    char magic[4] = {};
    png.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << name;
  }
  fs::remove_all(d);
}

// --slave: a Nanonis controller (no optical microscope's frames) is refused
// with one line, a net:// server that is not there too; on a rig file of the simulated board whose deflection A/D range
// is +-1 V, the first contact rails it, the rig latches the fault and
// retreats, and the command says so (exit 1, one line, "slave" in the JSON).
TEST(AssembleCli, OnARigSlaveTheFaultIsReportedAndOtherKindsAreRefused) {
  const fs::path d = temp_dir();
  const std::string targets = write(d / "t.json", R"({"targets_m": [[15e-6, 10e-6]]})");
  const std::string out = (d / "r.json").string();
  {
    const auto r = run({"assemble", "--sample", "particles", "--targets", targets, "-o", out, "--slave",
                        "nanonis://127.0.0.1:1"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("frames"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  {
    // net:// with no task-serve there: one line naming the server (tests/cli/test_assemble_link_cli.cpp has one).
    const auto r = run({"assemble", "--sample", "particles", "--targets", targets, "-o", out, "--slave",
                        "net://127.0.0.1:1"});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("127.0.0.1:1"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  telenano::json::Value rig = telenano::json::parse_file(std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/thesis-daq-sim.json");
  rig["values"]["deflection_range"] = 3;  // +-1 V
  const std::string rig_path = write(d / "rig.json", rig.dump_pretty());
  const auto r = run({"assemble", "--sample", "particles", "--count", "2", "--targets", targets, "-o", out, "--slave",
                      "comedi:" + rig_path});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("latched a fault and retreated"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const telenano::json::Value summary = telenano::json::parse(r.out);
  const telenano::json::Value* slave = summary.find("slave");
  ASSERT_NE(slave, nullptr) << r.out;
  EXPECT_EQ(slave->find("kind")->as_string(), "comedi");
  EXPECT_TRUE(slave->find("retreated")->as_bool());
  EXPECT_EQ(slave->find("faults")->as_array().at(0).as_string(), "saturation");
  fs::remove_all(d);
}
