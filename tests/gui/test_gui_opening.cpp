// The session's rig opened and approached off the UI thread (docs/user-guide.md
// "The slave"): on `telenano rig-sim` (loopback, real time, killed by its
// pid if the test fails first) the window draws frames while the approach
// runs, the status bar says how far it is, and the session starts at the
// scenario's gap when it is done; an approach that finds no surface ends
// in one clear line in the banner, the window still drawing.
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

// A rig file for rig-sim: the shipped one with `values` on top. The link
// gets 1 s to reply (the shipped 0.1 s is a fault on this shared machine
// while llvmpipe draws the window; these tests are about the window).
std::string rig_file(const fs::path& dir, const json::Value& values) {
  json::Value rig = read_json(fs::path(TELENANO_SOURCE_DIR) / "assets/rigs/nanonis.json");
  rig["values"]["reply_timeout_s"] = 1.0;
  rig["values"]["min_io_rate_hz"] = 5.0;
  for (const auto& [k, v] : values.as_object()) rig["values"][k] = v;
  const fs::path path = dir / "lab.json";
  std::ofstream(path) << rig.dump_pretty();
  return path.string();
}

int rig_sim_port(test_cli::ServerProcess& server) {
  if (!server.started()) return 0;
  const std::string line = server.line(10);
  return line.empty() ? 0 : int(json::parse(line).find("nanonis_port")->as_number());
}

test_cli::Result play(const fs::path& dir, const std::string& script, const std::string& slave) {
  const fs::path path = dir / "script.txt";
  std::ofstream(path) << script;
  return test_cli::run({"gui", "--script", path.string(), "--out-dir", (dir / "out").string(), "--watchdog-periods", "100",
                        "--slave", slave},
                       kXvfb);
}

}  // namespace

// The approach at 0.3 um/s (3 um/s before the first touch): seconds of real
// time from rig-sim's start, during which a UI-thread approach would draw
// no frame at all.
TEST(GuiOpening, FramesKeepComingWhileARigSimApproachRuns) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-opening");
  test_cli::ServerProcess server("rig-sim", {"--nanonis-port", "0"});
  const int port = rig_sim_port(server);
  ASSERT_GT(port, 0) << "rig-sim prints its listening line";
  json::Value values;
  values["approach_speed_m_per_s"] = 0.3e-6;
  const std::string slave = "nanonis://127.0.0.1:" + std::to_string(port) + "?rig=" + rig_file(dir, values);
  const std::string script = "frames 3\nscreenshot " + (dir / "a.png").string() + "\nuntil session_running 90\nwait 0.3\n"
                             "screenshot " + (dir / "b.png").string() + "\nquit\n";
  const auto run = play(dir, script, slave);
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value a = read_json(dir / "a.json");
  EXPECT_EQ(number(a, "session_opening"), 1) << "the third frame is drawn during the approach";
  EXPECT_EQ(number(a, "session_running"), 0);
  EXPECT_NE(text(a, "session_opening_text").find("approaching nanonis://127.0.0.1:"), std::string::npos);
  const json::Value b = read_json(dir / "b.json");
  EXPECT_EQ(text(b, "session_error"), "");
  EXPECT_EQ(number(b, "session_opening"), 0);
  EXPECT_GT(number(b, "frames_while_opening"), 3);
  EXPECT_EQ(text(b, "slave_kind"), "nanonis");
  // touch-si starts 0.6 um above the surface: the model the loop renders
  // from starts at the gap the approach measured (LVDT-free here: rig-sim's
  // Z; 0.1 um for the deflection threshold's offset and the approach's steps).
  EXPECT_NEAR(number(b, "gap_m"), 0.6e-6, 0.1e-6);
}

TEST(GuiOpening, AnApproachThatFindsNoSurfaceSaysSoAndTheWindowGoesOn) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-opening-fail");
  test_cli::ServerProcess server("rig-sim", {"--nanonis-port", "0"});
  const int port = rig_sim_port(server);
  ASSERT_GT(port, 0) << "rig-sim prints its listening line";
  json::Value values;
  values["approach_max_travel_m"] = 20e-9;  // far short of rig-sim's start gap
  const std::string slave = "nanonis://127.0.0.1:" + std::to_string(port) + "?rig=" + rig_file(dir, values);
  const std::string script = "until session_error 60\nframes 3\nscreenshot " + (dir / "a.png").string() + "\nquit\n";
  const auto run = play(dir, script, slave);
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value a = read_json(dir / "a.json");
  EXPECT_NE(text(a, "session_error").find("approach: no surface within 2e-08 m"), std::string::npos) << text(a, "session_error");
  EXPECT_EQ(number(a, "session_running"), 0);
  EXPECT_EQ(number(a, "session_opening"), 0);
  EXPECT_NE(a.find("widgets")->find("fault_banner"), nullptr) << "the banner says it";
}
