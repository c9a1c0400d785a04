// The link across two processes on loopback (docs/network.md): `telenano
// slave-serve` in one, `telenano teleop --slave net://` in another - each
// scheme through the master's emulator at a 200 ms round trip and 10 % loss,
// the undelayed baseline, and a wrong key refused. The server is started
// with --sessions N so that it ends by itself; a guard kills it (by its pid)
// if a test fails first. Every run is bounded (a few seconds, loopback only).
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/common/server_process.hpp"

using namespace telenano;
using telenano::test_cli::listening_port;
using telenano::test_cli::run_line;
using telenano::test_cli::ServerProcess;

namespace {

std::string key_file(const std::string& name, const std::string& hex) {
  const std::string path = ::testing::TempDir() + name + "-" + std::to_string(::getpid()) + ".key";
  std::ofstream(path) << hex << "\n";
  ::chmod(path.c_str(), 0600);
  return path;
}

}  // namespace

TEST(CliLink, EachSchemeAcrossTwoProcessesThroughA200MsLossyLinkKeepsTheTipSafe) {
  const std::vector<std::string> schemes = {"none", "wave", "tdpa", "model-mediated"};
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", std::to_string(schemes.size())});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0) << "slave-serve prints its listening line";
  for (const std::string& scheme : schemes) {
    SCOPED_TRACE(scheme);
    const auto r = run_line("teleop --scenario touch-si --duration-s 1.5 --slave net://127.0.0.1:" +
                            std::to_string(port) + " --scheme " + scheme +
                            " --link-delay-ms 100 --link-loss 0.1 --link-seed 7");
    ASSERT_EQ(r.status, 0) << r.err;
    const json::Value v = json::parse(r.out);
    const json::Value& link = *v.find("link");
    EXPECT_EQ(link.find("scheme")->as_string(), scheme);
    // The master measures the emulated round trip (2 x 100 ms) plus the
    // loopback's and the two loops' share: a few ms on a loaded machine.
    EXPECT_NEAR(link.find("rtt_ms")->find("mean")->as_number(), 200, 15);
    EXPECT_EQ(link.find("dead_ticks")->as_number(), 0) << "10 % loss never silences the link for 3 heartbeats";
    const json::Value& datagrams = *link.find("datagrams");
    EXPECT_EQ(datagrams.find("unauthenticated")->as_number(), 0);
    EXPECT_EQ(datagrams.find("malformed")->as_number(), 0);
    // 10 % of both directions' datagrams lost, ~3000 each way: binomial sd
    // ~ 24 on ~ 600; 6 sd either side.
    EXPECT_NEAR(datagrams.find("emulator_lost")->as_number(), 0.1 * (datagrams.find("sent")->as_number() / 0.9 +
                                                                      datagrams.find("received")->as_number() / 0.9),
                150);
    // The slave's own summary: it ended with the master's bye, its measured
    // force never above its limit.
    const json::Value& slave = *link.find("slave");
    ASSERT_TRUE(slave.is_object()) << "the slave's summary came back over TCP";
    EXPECT_EQ(slave.find("end")->as_string(), "bye");
    EXPECT_LE(slave.find("max_force_N")->as_number(), slave.find("force_limit_N")->as_number());
    EXPECT_GT(slave.find("master_datagrams")->as_number(), 1000) << "the stream arrived (1.5 s at 1 kHz, 10 % lost)";
    // The server prints each session's summary as it ends.
    const std::string summary = server.line(10);
    ASSERT_FALSE(summary.empty());
    EXPECT_EQ(json::parse(summary).find("scheme")->as_string(), scheme);
  }
  const std::string bye = server.line(10);
  ASSERT_FALSE(bye.empty());
  const json::Value stopped = json::parse(bye);
  EXPECT_TRUE(stopped.find("stopped")->as_bool());
  EXPECT_EQ(stopped.find("sessions")->as_number(), double(schemes.size()));
  ASSERT_TRUE(server.exits_within(10)) << "--sessions ends the server";
  EXPECT_EQ(server.status(), 0);
}

TEST(CliLink, UndelayedAcrossTwoProcessesTouchesAsTheSingleProcessRun) {
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1"});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  const auto local = run_line("teleop --scenario touch-si --duration-s 1.5");
  // --watchdog-periods 50: the shared 2-core machine holds every real-time
  // thread 5-120 ms now and then (docs/network.md, "The watchdog trips under
  // load"); a 5-period watchdog would then latch and leave nothing to compare.
  const auto remote = run_line("teleop --scenario touch-si --duration-s 1.5 --watchdog-periods 50 --slave net://127.0.0.1:" +
                               std::to_string(port));
  ASSERT_EQ(local.status, 0) << local.err;
  ASSERT_EQ(remote.status, 0) << remote.err;
  const json::Value a = json::parse(local.out), b = json::parse(remote.out);
  EXPECT_LT(b.find("link")->find("rtt_ms")->find("mean")->as_number(), 10) << "loopback, no emulator";
  EXPECT_EQ(b.find("link")->find("dead_ticks")->as_number(), 0);
  EXPECT_FALSE(a.find("link")) << "the single-process path has no link object";
  // 1.5 s at 1 kHz: simulated ticks here, wall-clock ticks there (the stop lands a few ticks late).
  EXPECT_NEAR(a.find("loop")->find("ticks")->as_number(), b.find("loop")->find("ticks")->as_number(), 15);
  // Contact comes within 20 ms of the single-process run's (about a tick
  // each way on loopback, and the wall clock's wake jitter).
  EXPECT_EQ(b.find("faults")->find("watchdog")->as_number(), 0);
  ASSERT_TRUE(b.find("contact_time_s")->is_number()) << "contact reached across the link";
  EXPECT_NEAR(b.find("contact_time_s")->as_number(), a.find("contact_time_s")->as_number(), 0.02);
  ASSERT_TRUE(server.exits_within(10));
}

TEST(CliLink, AWrongKeyIsRefusedInOneLineAndTheRightOneIsServed) {
  const std::string right = key_file("right", std::string(64, 'a')), wrong = key_file("wrong", std::string(64, 'b'));
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1", "--key-file", right});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  const std::string slave = " --slave net://127.0.0.1:" + std::to_string(port);
  const auto refused = run_line("teleop --scenario touch-si --duration-s 0.3" + slave + " --key-file " + wrong);
  test_cli::expect_one_line_refusal(refused, "wrong key", "127.0.0.1:" + std::to_string(port));
  const auto loopback = run_line("teleop --scenario touch-si --duration-s 0.3" + slave);
  EXPECT_EQ(loopback.status, 2) << "the published loopback key is not this server's key";
  const auto served = run_line("teleop --scenario touch-si --duration-s 0.3" + slave + " --key-file " + right);
  ASSERT_EQ(served.status, 0) << served.err;
  EXPECT_EQ(json::parse(served.out).find("link")->find("slave")->find("end")->as_string(), "bye");
  server.line(10);  // the session's summary
  const json::Value stopped = json::parse(server.line(10));
  EXPECT_GE(stopped.find("refused_connections")->as_number(), 2) << "both wrong keys counted";
  ASSERT_TRUE(server.exits_within(10));
  std::remove(right.c_str());
  std::remove(wrong.c_str());
}

// `push --slave net://`: the rig procedure (approach to the load, then the
// stage moved along +y) across the link, on the server's Nano Simulator.
TEST(CliLink, APushAcrossTheLinkPressesAtTheLoadAndRecordsEachTick) {
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1"});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  const std::string slave = " --slave net://127.0.0.1:" + std::to_string(port);
  const std::string csv = ::testing::TempDir() + "link-push-" + std::to_string(::getpid()) + ".csv";
  // Refused in one line before any connection (the server still waits for its one session).
  test_cli::expect_one_line_refusal(run_line("push --preset thesis-6.3.4 --scheme model-mediated -o " + csv + slave),
                                    "model-mediated", "teleop");
  test_cli::expect_one_line_refusal(run_line("push --preset thesis-6.3.4 --scheme wave -o " + csv), "--scheme",
                                    "net://");
  const auto r = run_line("push --preset thesis-6.3.4 --distance-m 1e-6 --load-N 50e-9 -o " + csv + slave);
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value v = json::parse(r.out);
  // 1 um at the preset's 1 um/s, one row per 1 ms tick, both ends included.
  EXPECT_EQ(v.find("rows")->as_number(), 1001);
  const json::Value& link = *v.find("link");
  EXPECT_EQ(link.find("dead_ticks")->as_number(), 0);
  EXPECT_EQ(link.find("slave")->find("end")->as_string(), "bye");
  EXPECT_LE(link.find("slave")->find("max_force_N")->as_number(), link.find("slave")->find("force_limit_N")->as_number());
  // The push runs at the load the approach pressed to: the mean force of
  // the trace within 20 % of 50 nN (it rises and falls as the stage slides
  // under the tip; 49 nN measured, the rows between 32 and 65 nN).
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,x_m,y_m,z_m,deflection_V,zeta_z_m,F_N");
  double sum = 0, y0 = NAN, y1 = NAN;
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<double> f;
    for (std::size_t at = 0; at <= line.size();) {
      const std::size_t end = std::min(line.find(',', at), line.size());
      f.push_back(std::stod(line.substr(at, end - at)));
      at = end + 1;
    }
    ASSERT_EQ(f.size(), 7u);
    if (n == 0) y0 = f[2];
    y1 = f[2], sum += f[6], ++n;
  }
  ASSERT_EQ(n, 1001);
  EXPECT_NEAR(sum / n, 50e-9, 10e-9);
  // The last row reads the stage a round trip plus the stage's settling
  // (25 ms, thesis Fig. 3.17) behind the command: at 1 um/s, up to ~35 nm
  // short of the distance (10 nm measured on loopback).
  EXPECT_NEAR(y1 - y0, 1e-6, 40e-9) << "the stage moved the distance along +y";
  EXPECT_LE(y1 - y0, 1e-6 + 1e-9) << "never beyond the command";
  ASSERT_TRUE(server.exits_within(10));
  std::remove(csv.c_str());
}

// Recording at both ends (docs/network.md, "Recording"): the master's
// file (teleop --record, what the operator felt) and the slave's
// (slave-serve --record-dir, the truth), each with the link's delay per
// sample, both replayed by `telenano replay`.
TEST(CliLink, BothEndsRecordTheSessionWithTheLinkDelayAndReplayReadsEither) {
  const std::string dir = ::testing::TempDir() + "link-rec-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1", "--record-dir", dir});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  const std::string master = dir + "/master.tnrec";
  // D = 25 ms one way: a 50 ms round trip.
  const auto r = run_line("teleop --scenario touch-si --duration-s 1 --watchdog-periods 50 --link-delay-ms 25 --record " +
                          master + " --slave net://127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value summary = json::parse(server.line(10));
  const json::Value* rec = summary.find("recording");
  ASSERT_TRUE(rec && rec->is_object()) << "the session's summary names its recording";
  EXPECT_EQ(rec->find("dropped")->as_number(), 0);
  EXPECT_TRUE(rec->find("error")->is_null());
  const std::string slave = rec->find("path")->as_string();
  ASSERT_TRUE(server.exits_within(10));

  const auto m = run_line("replay " + master);
  const auto s = run_line("replay " + slave + " -o " + dir + "/slave.csv");
  ASSERT_EQ(m.status, 0) << m.err;
  ASSERT_EQ(s.status, 0) << s.err;
  const json::Value mj = json::parse(m.out), sj = json::parse(s.out);
  EXPECT_EQ(mj.find("end")->as_string(), "master");
  EXPECT_EQ(sj.find("end")->as_string(), "slave");
  EXPECT_TRUE(mj.find("complete")->as_bool());
  EXPECT_TRUE(sj.find("complete")->as_bool());
  // The master: one row per tick of its 1 s; the slave: one per tick of its
  // loop, which runs from the set-up to the end of its retreat (> 1 s).
  EXPECT_NEAR(mj.find("samples")->as_number(), 1000, 15);
  EXPECT_GT(sj.find("samples")->as_number(), 1000);
  // The delay per sample at each end: the data's one-way share of the
  // 50 ms round trip plus its wait for the next tick (<= 1 ms, the loop's
  // period, a few ms when the shared machine holds a thread): 25-30 ms.
  for (const json::Value* j : {&mj, &sj}) {
    const json::Value* d = j->find("link_delay_s");
    ASSERT_TRUE(d && d->is_object()) << j->dump();
    EXPECT_GT(d->find("median")->as_number(), 0.025);
    EXPECT_LT(d->find("median")->as_number(), 0.030);
  }
  // The slave's file holds the truth: the press reached the sample there.
  EXPECT_TRUE(sj.find("first_contact_s")->is_number());
  EXPECT_GT(sj.find("max_F_s_N")->as_number(), 0);
  std::ifstream csv(dir + "/slave.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",link_delay_s"), std::string::npos) << header;
  std::filesystem::remove_all(dir);
}

// A rig slave behind slave-serve (docs/network.md "Serving a rig"): the
// simulated DAQ board wired as the thesis rig (comedi:sim), approached at
// the server to the master's scenario gap, then driven across the link. The
// touch matches `teleop --slave comedi:sim` in one process, and at the end
// the rig's own retreat has latched (its "loop" fault), the soft limit of
// its approach set.
TEST(CliLink, ARigSlaveServedAcrossTheLinkTouchesAsInOneProcessAndRetreatsByItsOwnRules) {
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1", "--slave", "comedi:sim"});
  ASSERT_TRUE(server.started());
  const std::string hello = server.line(10);
  const int port = listening_port(hello);
  ASSERT_GT(port, 0);
  EXPECT_EQ(json::parse(hello).find("slave")->as_string(), "comedi:sim");
  const auto local = run_line("teleop --scenario touch-si --duration-s 1.5 --slave comedi:sim");
  // --watchdog-periods 50: as in the undelayed test above (the shared machine's holds).
  const auto remote = run_line("teleop --scenario touch-si --duration-s 1.5 --watchdog-periods 50 --slave net://127.0.0.1:" +
                               std::to_string(port));
  ASSERT_EQ(local.status, 0) << local.err;
  ASSERT_EQ(remote.status, 0) << remote.err;
  const json::Value a = json::parse(local.out), b = json::parse(remote.out);
  ASSERT_TRUE(a.find("contact_time_s")->is_number());
  ASSERT_TRUE(b.find("contact_time_s")->is_number()) << "contact reached across the link";
  // Both approached to the same 0.6 um gap by the rig's approach, then the
  // same operator: contact within 20 ms (a tick each way, the wall clock's wake jitter).
  EXPECT_NEAR(b.find("contact_time_s")->as_number(), a.find("contact_time_s")->as_number(), 0.02);
  // The steady force ratio is the FRS' (1 ideally, Eq. 5.11); the board's
  // quantisation and noise and the link's tick keep it within 2 % of the local run's.
  EXPECT_NEAR(b.find("steady_force_ratio")->as_number(), a.find("steady_force_ratio")->as_number(), 0.02);
  const json::Value* at_slave = b.find("link")->find("slave");
  EXPECT_EQ(at_slave->find("end")->as_string(), "bye");
  EXPECT_LT(at_slave->find("max_force_N")->as_number(), at_slave->find("force_limit_N")->as_number());
  const json::Value* device = at_slave->find("device");
  ASSERT_TRUE(device) << "the session summary carries the device's own status";
  EXPECT_EQ(device->find("kind")->as_string(), "comedi");
  ASSERT_TRUE(device->find("soft_limit_z_m")->is_number()) << "the approach at the server set the soft limit";
  bool loop_fault = false;
  for (const auto& f : device->find("faults")->as_array()) loop_fault = loop_fault || f.as_string() == "loop";
  EXPECT_TRUE(loop_fault) << "the session's end asked the rig for its own (latched) retreat";
  ASSERT_TRUE(server.exits_within(10));
}

// A slave-serve does not serve another one: net:// is refused in one line, exit 2.
TEST(CliLink, SlaveServeRefusesANetSlaveInOneLine) {
  const std::string net = "slave-serve --listen 127.0.0.1:0 --slave net://127.0.0.1:9 --sessions 1";
  const auto refused = run_line(net);
  test_cli::expect_one_line_refusal(refused, net, "no chaining");
  EXPECT_NE(refused.err.find("net://127.0.0.1:9"), std::string::npos) << "names what it refused";
  EXPECT_TRUE(refused.out.empty()) << "no listening line: nothing was served";
  const std::string empty = "slave-serve --listen 127.0.0.1:0 --slave comedi: --sessions 1";
  test_cli::expect_one_line_refusal(run_line(empty), empty, "comedi: needs a rig file");
}

// A Nanonis controller behind slave-serve, three processes on loopback
// (docs/network.md "Serving a rig"): `rig-sim` (the Nanonis-protocol
// virtual AFM), `slave-serve --slave nanonis://` (approaches it to the
// scenario's gap, keeps the rig's safety) and `teleop --slave net://`. The
// touch reaches contact and its steady force ratio is within 10 % of the
// in-process run's (issue 14's "done" for nanonis://, here across two
// links: the rig's TCP round trips and the link's UDP).
TEST(CliLink, ANanonisRigBehindSlaveServeAcrossThreeProcessesTouchesAsInProcess) {
  ServerProcess rig("rig-sim", {"--nanonis-port", "0"});
  ASSERT_TRUE(rig.started());
  const std::string rig_hello = rig.line(10);
  ASSERT_FALSE(rig_hello.empty()) << "rig-sim did not listen";
  const int nanonis_port = int(json::parse(rig_hello).find("nanonis_port")->as_number());
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1", "--slave",
                        "nanonis://127.0.0.1:" + std::to_string(nanonis_port)});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  const auto local = run_line("teleop --scenario touch-si --duration-s 1.5");
  const auto remote = run_line("teleop --scenario touch-si --duration-s 1.5 --watchdog-periods 50 --slave net://127.0.0.1:" +
                               std::to_string(port));
  ASSERT_EQ(local.status, 0) << local.err;
  ASSERT_EQ(remote.status, 0) << remote.err;
  const json::Value a = json::parse(local.out), b = json::parse(remote.out);
  ASSERT_TRUE(b.find("contact_time_s")->is_number()) << "contact reached across both links";
  const double ra = a.find("steady_force_ratio")->as_number(), rb = b.find("steady_force_ratio")->as_number();
  EXPECT_NEAR(rb, ra, 0.1 * std::abs(ra));
  const json::Value* device = b.find("link")->find("slave")->find("device");
  ASSERT_TRUE(device);
  EXPECT_EQ(device->find("kind")->as_string(), "nanonis");
  EXPECT_TRUE(b.find("link")->find("slave_faults")->as_array().empty() ||
              b.find("link")->find("slave_faults")->as_array()[0].as_string() == "ended")
      << "no fault before the session's end";
  ASSERT_TRUE(server.exits_within(10));
}

// A rig fault at the served side reaches the master during the session:
// the Nanonis controller (rig-sim) dies mid-session; the served slave
// latches "link_lost" and retreats by the rig's rules, the session's stream
// says "device" from then on, the master's loop fails safe (its "slave"
// fault counts ticks) and its JSON names the fault and when it heard it.
TEST(CliLink, ARigFaultAtTheServedSideReachesTheMasterDuringTheSession) {
  ServerProcess rig("rig-sim", {"--nanonis-port", "0"});
  ASSERT_TRUE(rig.started());
  const std::string rig_hello = rig.line(10);
  ASSERT_FALSE(rig_hello.empty()) << "rig-sim did not listen";
  const int nanonis_port = int(json::parse(rig_hello).find("nanonis_port")->as_number());
  ServerProcess server({"--listen", "127.0.0.1:0", "--sessions", "1", "--slave",
                        "nanonis://127.0.0.1:" + std::to_string(nanonis_port)});
  ASSERT_TRUE(server.started());
  const int port = listening_port(server.line(10));
  ASSERT_GT(port, 0);
  // The controller dies 1.5 s after the master starts (its set-up and the
  // rig's approach take well under that on loopback), inside the 3 s session.
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    rig.kill_now();
  });
  const auto remote = run_line("teleop --scenario touch-si --duration-s 3 --watchdog-periods 50 --slave net://127.0.0.1:" +
                               std::to_string(port));
  killer.join();
  ASSERT_EQ(remote.status, 0) << remote.err;
  const json::Value b = json::parse(remote.out);
  const json::Value* link = b.find("link");
  bool device = false;
  for (const auto& f : link->find("slave_faults")->as_array()) device = device || f.as_string() == "device";
  EXPECT_TRUE(device) << remote.out;
  ASSERT_TRUE(link->find("slave_fault_s")->is_number());
  EXPECT_GT(b.find("faults")->find("slave")->as_number(), 0) << "the master's loop failed safe";
  const json::Value* at_slave = link->find("slave")->find("device");
  ASSERT_TRUE(at_slave);
  bool lost = false;
  for (const auto& f : at_slave->find("faults")->as_array()) lost = lost || f.as_string() == "link_lost";
  EXPECT_TRUE(lost) << "the served rig latched the lost controller";
  EXPECT_TRUE(at_slave->find("retreated")->as_bool());
  ASSERT_TRUE(server.exits_within(10));
}
