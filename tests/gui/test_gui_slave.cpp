// The app on another slave than its own simulator (docs/rig.md, docs/network.md):
// `telenano gui --slave comedi:sim` (the simulated DAQ board wired as the
// thesis rig) and `--slave net://` against a `telenano slave-serve` this
// test starts on loopback (bounded: --sessions 1, killed by its pid if the
// test fails first), each driven by a scripted press on the virtual master
// under Xvfb; `--observe` on a session a teleop master drives there; the
// slave chooser's failure line and its disconnect; bad --slave and
// --observe texts refused in one line with exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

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

const json::Value& values(const json::Value& doc) { return *doc.find("values"); }
double number(const json::Value& doc, const std::string& name) {
  const json::Value* v = values(doc).find(name);
  if (!v) throw std::runtime_error("no value " + name + " in the screenshot JSON");
  return v->is_bool() ? double(v->as_bool()) : v->as_number();
}
std::string text(const json::Value& doc, const std::string& name) {
  const json::Value* v = values(doc).find(name);
  return v && v->is_string() ? v->as_string() : "";
}

// The port a slave-serve listens on (its first line; 0: none within 10 s).
int served_port(test_cli::ServerProcess& server) {
  return server.started() ? test_cli::listening_port(server.line(10)) : 0;
}

// A press on the virtual master (150 px: a 1.5 N finger) held until the
// tip touches, then a screenshot DIR/NAME.png (and its JSON).
std::string press_until_contact(const fs::path& dir, const std::string& name) {
  return "wait 1.5\nmove @master 0.5 0.3\nframes 1\ndown\nframes 2\nmove @master 0.5 0.8\nuntil contact 20\nwait 1.0\n"
         "screenshot " + (dir / (name + ".png")).string() + "\nup\nquit\n";
}

// Plays `script` in the window with `more` options (the watchdog at 100
// periods: on this shared machine a preemption of a few ms would latch it
// by design, and these tests are about the slave, not the scheduler).
test_cli::Result play(const fs::path& dir, const std::string& script, const std::vector<std::string>& more) {
  const fs::path path = dir / "script.txt";
  std::ofstream(path) << script;
  std::vector<std::string> args = {"gui", "--script", path.string(), "--out-dir", (dir / "out").string(),
                                   "--watchdog-periods", "100"};
  args.insert(args.end(), more.begin(), more.end());
  return test_cli::run(args, kXvfb);
}

}  // namespace

// The simulated board: its A/D reads four channels (x, y, z LVDTs and the
// bridge) at the thesis board's 10 us a conversion, so every read takes
// 40 us of board time, the median and the p99 alike; the rig is approached
// to the scenario's 600 nm gap first, then the press reaches contact.
TEST(GuiSlave, ComediSimReachesContactAndTheStatusBarShowsTheBoardsFigures) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-comedi");
  const auto run = play(dir, press_until_contact(dir, "comedi"), {"--slave", "comedi:sim"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "comedi.json");
  EXPECT_EQ(text(doc, "slave"), "comedi:sim");
  EXPECT_EQ(text(doc, "session_error"), "");
  EXPECT_EQ(number(doc, "contact"), 1);
  EXPECT_EQ(text(doc, "slave_kind"), "comedi");
  // 4 conversions x 10 us (thesis-daq-sim.json), exactly: the board's own timing.
  EXPECT_NEAR(number(doc, "slave_latency_ms_p50"), 0.04, 1e-9);
  EXPECT_NEAR(number(doc, "slave_latency_ms_p99"), 0.04, 1e-9);
  // One read a tick of the 1 kHz loop: at most the loop's rate (+1 % for the
  // approach's reads counted against the same clock), and more than half
  // of it even when this shared machine skips periods.
  EXPECT_GT(number(doc, "slave_io_rate_hz"), 500);
  EXPECT_LT(number(doc, "slave_io_rate_hz"), 1010);
  EXPECT_EQ(number(doc, "slave_faults"), 0);
  EXPECT_NE(doc.find("widgets")->find("slave_status"), nullptr) << "the status bar shows the slave";
}

// Across the link on loopback: the slave-serve's Nano Simulator streams at
// its 1 kHz loop, the round trip is under a millisecond or two here (a
// loaded machine holds a thread for tens of ms now and then: p99 < 100 ms),
// and the session ends with the master's goodbye, so the server's one
// session is over and it exits by itself.
TEST(GuiSlave, NetSlaveServeReachesContactAndTheStatusBarShowsTheLinksFigures) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  test_cli::ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1"});
  const int port = served_port(server);
  ASSERT_GT(port, 0) << "slave-serve prints its listening line";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-net");
  const std::string slave = "net://127.0.0.1:" + std::to_string(port);
  const auto run = play(dir, press_until_contact(dir, "net"), {"--slave", slave});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value doc = read_json(dir / "net.json");
  EXPECT_EQ(text(doc, "slave"), slave);
  EXPECT_EQ(number(doc, "contact"), 1);
  EXPECT_EQ(text(doc, "slave_kind"), "net");
  EXPECT_GT(number(doc, "slave_io_rate_hz"), 500);
  EXPECT_LT(number(doc, "slave_io_rate_hz"), 1100);
  const double p50 = number(doc, "slave_latency_ms_p50"), p99 = number(doc, "slave_latency_ms_p99");
  EXPECT_GT(p50, 0);
  EXPECT_LT(p50, 20);
  EXPECT_GE(p99, p50);
  EXPECT_LT(p99, 100);
  // The server's session summary: ended by the master's goodbye.
  const std::string summary = server.line(10);
  ASSERT_FALSE(summary.empty());
  const json::Value s = json::parse(summary);
  EXPECT_EQ(s.find("end")->as_string(), "bye") << summary;
  EXPECT_TRUE(server.exits_within(10));
}

// An observer of a slave-serve session that `telenano teleop --slave net://`
// drives (6 s of touch-si): the frames come live (the remote loop's ticks
// grow between two screenshots), the master is seen connected, and a reset
// is refused by the server, which counts it in its last line.
TEST(GuiSlave, AnObserverSeesTheRemoteSessionLiveAndItsCommandIsRefused) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  test_cli::ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1"});
  const int port = served_port(server);
  ASSERT_GT(port, 0) << "slave-serve prints its listening line";
  const std::string at = "127.0.0.1:" + std::to_string(port);
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-observe");
  test_cli::Result master;
  std::thread teleop([&] {
    master = test_cli::run_line("teleop --scenario touch-si --duration-s 6 --slave net://" + at + " -o " +
                                test_cli::shell_quote((dir / "master.csv").string()));
  });
  const std::string script = "until observer_master_connected 20\nwait 0.5\nscreenshot " + (dir / "a.png").string() +
                             "\nwait 1.0\ndo reset-faults\nuntil observer_answer 5\nscreenshot " + (dir / "b.png").string() + "\nquit\n";
  const auto run = play(dir, script, {"--observe", at});
  teleop.join();
  ASSERT_EQ(run.status, 0) << run.err;
  ASSERT_EQ(master.status, 0) << master.err;
  const json::Value a = read_json(dir / "a.json"), b = read_json(dir / "b.json");
  EXPECT_EQ(text(a, "observing"), at);
  EXPECT_EQ(number(a, "observer_master_connected"), 1);
  EXPECT_EQ(number(a, "session_running"), 0) << "an observer runs no session of its own";
  EXPECT_NE(a.find("widgets")->find("observer_notice"), nullptr) << "read-only, said on screen";
  // Live: 1.3 s between the screenshots is ~1300 ticks of the remote 1 kHz
  // loop and ~40 frames at the observers' 30 Hz (half of each on a loaded machine).
  EXPECT_GT(number(b, "loop_ticks"), number(a, "loop_ticks") + 500);
  EXPECT_GT(number(b, "observer_frames"), number(a, "observer_frames") + 10);
  EXPECT_EQ(text(b, "observer_answer"), "observers cannot command");
  EXPECT_EQ(number(b, "refused_commands"), 1);
  // The server's lines: the session's summary, then its stop with the refusal counted.
  std::string last;
  for (std::string l = server.line(15); !l.empty(); l = server.line(5)) last = l;
  ASSERT_FALSE(last.empty());
  const json::Value stopped = json::parse(last);
  EXPECT_TRUE(stopped.find("stopped")->as_bool()) << last;
  EXPECT_EQ(stopped.find("refused_commands")->as_number(), 1) << last;
  EXPECT_TRUE(server.exits_within(10));
}

// The chooser's Connect on a slave that is not there: one line in the app
// (the session error), no session at all (never the simulator in its
// place), the app still running; Connect on sim brings a session back;
// Disconnect leaves none.
TEST(GuiSlave, AChooserFailureIsOneLineInTheAppAndNoSessionRuns) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-chooser");
  const std::string script = "wait 0.5\ndo slave nanonis://127.0.0.1:1\nwait 0.5\nscreenshot " +
                             (dir / "failed.png").string() + "\ndo slave sim\nwait 1.0\nscreenshot " +
                             (dir / "sim.png").string() + "\nclick @slave_disconnect\nwait 0.5\nscreenshot " +
                             (dir / "off.png").string() + "\nquit\n";
  const auto run = play(dir, script, {});
  ASSERT_EQ(run.status, 0) << run.err;
  const json::Value failed = read_json(dir / "failed.json");
  EXPECT_EQ(text(failed, "slave"), "nanonis://127.0.0.1:1");
  const std::string why = text(failed, "session_error");
  EXPECT_NE(why.find("127.0.0.1:1"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << "one line: " << why;
  EXPECT_EQ(number(failed, "session_running"), 0) << "no session runs on a slave that failed";
  EXPECT_NE(failed.find("widgets")->find("fault_banner"), nullptr) << "the banner says why";
  const json::Value sim = read_json(dir / "sim.json");
  EXPECT_EQ(text(sim, "session_error"), "");
  EXPECT_EQ(number(sim, "session_running"), 1);
  EXPECT_GT(number(sim, "loop_ticks"), 100);
  const json::Value off = read_json(dir / "off.json");
  EXPECT_EQ(text(off, "slave"), "");
  EXPECT_EQ(number(off, "session_running"), 0) << "disconnected: no session";
}

// Bad --slave texts and a slave that is not there: exit 2, one line on
// stderr naming it, before any session runs (the malformed ones before any
// window opens: no display needed).
TEST(GuiSlave, BadSlaveAddressesAreRefusedInOneLine) {
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --slave nanonis://nohost"), "nanonis://nohost",
                                    "nanonis:// needs HOST:PORT");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --slave serial:/dev/ttyS0"), "serial:", "unknown slave kind");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --link-delay-ms 100"), "--link-delay-ms",
                                    "--link-delay-ms needs --slave net://");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --slave net://192.0.2.1:5000"), "no key",
                                    "a --key-file is required");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --observe 127.0.0.1:5000 --slave comedi:sim"), "both",
                                    "--observe drives no slave");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --observe nowhere"), "--observe nowhere", "--observe");
  test_cli::expect_one_line_refusal(test_cli::run_line("gui --observe 192.0.2.1:5000"), "observe, no key",
                                    "a --key-file is required");
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  // Port 1 on loopback: nothing listens (connection refused at once).
  const fs::path dir = test_cli::scratch_dir("telenano-test-gui-badslave");
  const auto refused = play(dir, "wait 5\nquit\n", {"--slave", "net://127.0.0.1:1"});
  test_cli::expect_one_line_refusal(refused, "net://127.0.0.1:1", "--slave net://127.0.0.1:1");
  const auto missing = play(dir, "wait 5\nquit\n", {"--slave", "comedi:/nonexistent/rig.json"});
  test_cli::expect_one_line_refusal(missing, "comedi:/nonexistent", "/nonexistent/rig.json");
  const auto unobserved = play(dir, "wait 5\nquit\n", {"--observe", "127.0.0.1:1"});
  test_cli::expect_one_line_refusal(unobserved, "--observe 127.0.0.1:1", "--observe 127.0.0.1:1");
}
