// The app's calibration wizard (docs/user-guide.md "Calibration", docs/rig.md
// "Calibrations") under Xvfb: on the simulated DAQ rig with a hidden
// sensitivity the rig file does not know (--rig-set), the deflection
// calibration recovers it within the command's tolerance, the window keeps
// drawing while the worker runs, the saved file holds what `telenano
// calibrate -o` writes for the same slave (the same code, the same seeds),
// and Apply makes the session drive the slave with it; on rig-sim the
// window keeps drawing through a real-time calibration and Cancel stops
// one; the thermal calibration on the simulator recovers its k_c.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/common/server_process.hpp"
#include "tests/gui/window_run.hpp"

using namespace telenano;
namespace fs = std::filesystem;

namespace {

using test_gui::have_xvfb;
using test_gui::kXvfb;
using test_gui::read_json;

double number(const json::Value& doc, const std::string& name) {
  const json::Value* v = doc.find("values")->find(name);
  if (!v) throw std::runtime_error("no value " + name + " in the screenshot JSON");
  return v->is_bool() ? double(v->as_bool()) : v->as_number();
}
std::string text(const json::Value& doc, const std::string& name) {
  const json::Value* v = doc.find("values")->find(name);
  return v && v->is_string() ? v->as_string() : "";
}

test_cli::Result play(const fs::path& dir, const std::string& script, const std::vector<std::string>& more) {
  const fs::path path = dir / "script.txt";
  std::ofstream(path) << script;
  std::vector<std::string> args = {"gui", "--script", path.string(), "--out-dir", (dir / "out").string(), "--mode", "calibration"};
  args.insert(args.end(), more.begin(), more.end());
  return test_cli::run(args, kXvfb);
}

// The hidden truth of the simulated board: S = 40 nm/V where the rig file says 33.
const char* kHiddenS = "deflection_sensitivity_m_per_V=40e-9";

}  // namespace

TEST(GuiCalibrate, DeflectionOnComediSimRecoversAHiddenSAndSavesWhatTheCliWrites) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-calibrate");
  const fs::path gui_file = dir / "gui.cal.json", cli_file = dir / "cli.cal.json";
  const std::string script = "do calibrate cantilever lever-7\ndo calibrate run deflection\nuntil calibration_finished 120\n"
                             "frames 2\ndo calibrate save " + gui_file.string() + "\ndo calibrate apply\nframes 2\n"
                             "screenshot " + (dir / "deflection.png").string() + "\nquit\n";
  const auto run = play(dir, script, {"--slave", "comedi:sim", "--rig-set", kHiddenS});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "deflection.json");
  ASSERT_EQ(text(doc, "calibration_state"), "done") << text(doc, "calibration_message");
  // Within 2 % of the hidden S: the tolerance for `calibrate deflection`.
  EXPECT_NEAR(number(doc, "calibration_S_m_per_V"), 40e-9, 0.02 * 40e-9);
  EXPECT_GT(number(doc, "calibration_S_uncertainty_m_per_V"), 0);
  // The plot holds the approach-retract it came from (thousands of 1 ms ticks).
  EXPECT_GT(number(doc, "calibration_points"), 1000);
  // Closing the rig ramps z away by the rig file's retreat distance (2 um);
  // the LVDT reads the stage a few ms behind its reference ramp at 20 um/s.
  EXPECT_GT(number(doc, "calibration_backed_off_m"), 1.5e-6);
  EXPECT_LT(number(doc, "calibration_backed_off_m"), 2.1e-6);
  // Apply: the session drives the slave with the saved file.
  EXPECT_EQ(text(doc, "slave"), "comedi:sim?cal=" + gui_file.string());
  EXPECT_NE(doc.find("widgets")->find("calibration_plot"), nullptr);

  // The command line on the same slave: the same calibration file, value for value.
  const auto cli = test_cli::run({"calibrate", "deflection", "--slave", "comedi:sim", "--rig-set", kHiddenS, "--cantilever",
                                  "lever-7", "-o", cli_file.string()});
  ASSERT_EQ(cli.status, 0) << cli.err;
  const json::Value g = read_json(gui_file), c = read_json(cli_file);
  EXPECT_EQ(g.find("values")->dump(), c.find("values")->dump());
  EXPECT_EQ(g.find("cantilever")->dump(), c.find("cantilever")->dump());
  EXPECT_NEAR(g.find("values")->find("deflection_sensitivity_m_per_V")->as_number(), number(doc, "calibration_S_m_per_V"),
              1e-20);
}

// On `telenano rig-sim` (loopback, real time: the procedure takes seconds)
// with a hidden S of 50 nm/V: the window keeps drawing while the worker
// runs (a calibration on the UI thread would draw no frame until it was
// done), S comes back within 2 %, saved beside the rig file the slave
// applies it by itself; then a stage calibration cancelled mid-run stops.
// The rig file gives the link 1 s to reply (the shipped 0.1 s is a fault on
// this shared machine while llvmpipe draws the window; the test is about
// the wizard, not the link's deadline).
TEST(GuiCalibrate, OnRigSimTheWindowKeepsDrawingAndCancelStops) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-calibrate-rigsim");
  test_cli::ServerProcess server("rig-sim", {"--nanonis-port", "0", "--set", "deflection_sensitivity_m_per_V=0.05e-6"});
  ASSERT_TRUE(server.started());
  const std::string line = server.line(10);
  ASSERT_FALSE(line.empty()) << "rig-sim prints its listening line";
  const int port = int(json::parse(line).find("nanonis_port")->as_number());
  json::Value rig = read_json(fs::path(TELENANO_SOURCE_DIR) / "assets/rigs/nanonis.json");
  rig["values"]["reply_timeout_s"] = 1.0;
  rig["values"]["min_io_rate_hz"] = 5.0;
  std::ofstream(dir / "lab.json") << rig.dump_pretty();
  const std::string slave = "nanonis://127.0.0.1:" + std::to_string(port) + "?rig=" + (dir / "lab.json").string();
  const std::string script = "do calibrate run deflection\nuntil calibration_finished 120\nframes 2\n"
                             "do calibrate save " + (dir / "lab.cal.json").string() + "\ndo calibrate apply\nframes 2\n"
                             "screenshot " + (dir / "deflection.png").string() + "\n"
                             "do calibrate run stage\nuntil calibration_running 30\nwait 0.3\ndo calibrate cancel\n"
                             "until calibration_finished 60\nframes 2\nscreenshot " + (dir / "cancel.png").string() + "\nquit\n";
  const auto run = play(dir, script, {"--slave", slave});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "deflection.json");
  ASSERT_EQ(text(doc, "calibration_state"), "done") << text(doc, "calibration_message");
  EXPECT_NEAR(number(doc, "calibration_S_m_per_V"), 50e-9, 0.02 * 50e-9);
  EXPECT_GT(number(doc, "calibration_frames_while_running"), 5);
  // Beside the rig file: the slave applies it by itself, its text unchanged.
  EXPECT_EQ(text(doc, "slave"), slave);
  const json::Value saved = read_json(dir / "lab.cal.json");
  EXPECT_DOUBLE_EQ(saved.find("values")->find("deflection_sensitivity_m_per_V")->as_number(),
                   number(doc, "calibration_S_m_per_V"));
  const json::Value cancel = read_json(dir / "cancel.json");
  EXPECT_EQ(text(cancel, "calibration_state"), "cancelled") << text(cancel, "calibration_message");
  EXPECT_EQ(text(cancel, "calibration_kind"), "stage");
  EXPECT_NE(text(cancel, "calibration_message").find("left safe"), std::string::npos);
  EXPECT_EQ(cancel.find("values")->find("calibration_x_settling_time_s"), nullptr) << "no stage result from a cancelled run";
}

// The thermal method on the in-process simulator with k_c = 2 N/m (the
// calibration reads S and T, never k_c): within 5 %, the tolerance,
// and the same value as `calibrate spring-constant --set` prints.
TEST(GuiCalibrate, SpringConstantOnTheSimulatorRecoversKc) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-calibrate-spring");
  const std::string script = "do param cantilever_stiffness_N_per_m 2\ndo params hide\ndo calibrate run spring-constant\n"
                             "until calibration_finished 180\nframes 2\nscreenshot " + (dir / "spring.png").string() + "\nquit\n";
  const auto run = play(dir, script, {});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "spring.json");
  ASSERT_EQ(text(doc, "calibration_state"), "done") << text(doc, "calibration_message");
  const double k = number(doc, "calibration_k_c_N_per_m");
  EXPECT_NEAR(k, 2.0, 0.05 * 2.0);
  EXPECT_GT(number(doc, "calibration_k_c_uncertainty_N_per_m"), 0);
  const auto cli = test_cli::run({"calibrate", "spring-constant", "--set", "cantilever_stiffness_N_per_m=2"});
  ASSERT_EQ(cli.status, 0) << cli.err;
  EXPECT_DOUBLE_EQ(json::parse(cli.out).find("k_c_N_per_m")->as_number(), k);
}
