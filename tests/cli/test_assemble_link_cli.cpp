// `telenano assemble --slave net://` against `telenano task-serve` on
// loopback (docs/network.md "Assembling across the link"): the task rig's
// world at the server, its DAQ rig slave driven across the link, the OM
// frames, the AFM scan and the truth over the link's TCP. Each session is
// the pipeline's ~50 simulated seconds in real time (about a minute).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/common/server_process.hpp"

namespace fs = std::filesystem;
using telenano::test_cli::expect_one_line_refusal;
using telenano::test_cli::listening_port;
using telenano::test_cli::run;
using telenano::test_cli::ServerProcess;

namespace {

// The sample of tests/tasks/test_rig_assembly.cpp: two particles of 1 um,
// one pushed to a target 6 um away, the other never touched.
struct Files {
  fs::path dir;
  std::string sample, targets;
};
Files files(const std::string& name) {
  Files f;
  f.dir = telenano::test_cli::scratch_dir("telenano-assemble-link-" + name);
  f.sample = (f.dir / "sample.json").string();
  f.targets = (f.dir / "targets.json").string();
  std::ofstream(f.sample) << R"({"xreal_m": 30e-6, "yreal_m": 30e-6, "particles": [)"
                          << R"({"x_m": 8e-6, "y_m": 12e-6, "radius_m": 1e-6}, {"x_m": 20e-6, "y_m": 22e-6, "radius_m": 1e-6}]})";
  std::ofstream(f.targets) << R"({"targets_m": [[14e-6, 12.5e-6]]})";
  return f;
}

telenano::json::Value assemble(const Files& f, const std::string& slave, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"assemble", f.sample, "--targets", f.targets, "-o", (f.dir / "r.json").string(),
                                   "--slave", slave, "--seed", "3"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run(args);
  EXPECT_EQ(r.status, 0) << slave << "\n" << r.err;
  if (r.status != 0) return {};
  return telenano::json::parse(r.out);
}

double error_of(const telenano::json::Value& summary) {
  const telenano::json::Value* e = summary.find("max_error_m");
  return e && e->is_number() ? e->as_number() : NAN;
}

// The same task in process on the rig slave (comedi:sim) and across the
// link on the task-serve's: both place the particle within 150 nm of the
// target and within 100 nm of each other (the tolerances of the comedi:sim
// test, tests/tasks/test_rig_assembly.cpp: detection, calibration, H_xy;
// the link adds its round trip to when each reference reaches the board).
void same_task_across_the_link(const std::string& name, const std::vector<std::string>& link_options,
                               double min_rtt_ms) {
  const Files f = files(name);
  const telenano::json::Value in_process = assemble(f, "comedi:sim");
  ServerProcess server("task-serve", {"--listen", "127.0.0.1:0", "--sessions", "1"});
  const int port = listening_port(server.line(20));
  ASSERT_GT(port, 0);
  const telenano::json::Value across = assemble(f, "net://127.0.0.1:" + std::to_string(port), link_options);
  ASSERT_TRUE(in_process.is_object() && across.is_object());
  EXPECT_TRUE(across.find("feasible")->as_bool());
  EXPECT_LT(error_of(in_process), 150e-9);
  EXPECT_LT(error_of(across), 150e-9);
  EXPECT_LT(std::abs(error_of(across) - error_of(in_process)), 100e-9)
      << error_of(across) << " across, " << error_of(in_process) << " in process";
  const telenano::json::Value& link = *across.find("link");
  // The pipeline's frames (25 of the scan, the tip calibration's, the frozen
  // and post-push images), its scan and its truth went over the TCP channel.
  EXPECT_GT(link.find("world_requests")->as_number(), 30);
  EXPECT_GT(link.find("world_bytes")->as_number(), 1e6);
  EXPECT_EQ(link.find("dead_ticks")->as_number(), 0);
  EXPECT_GE(link.find("rtt_ms")->find("mean")->as_number(), min_rtt_ms);
  // The slave's end: the rig's soft limit set past T1's contact, the
  // session's end its retreat (the loop fault it asked for), no other fault.
  const telenano::json::Value& device = *link.find("slave")->find("device");
  EXPECT_EQ(device.find("kind")->as_string(), "comedi");
  EXPECT_TRUE(device.find("soft_limit_z_m")->is_number());
  EXPECT_TRUE(device.find("retreated")->as_bool());
  for (const auto& fault : device.find("faults")->as_array()) EXPECT_EQ(fault.as_string(), "loop");
  EXPECT_EQ(link.find("slave")->find("end")->as_string(), "bye");
  EXPECT_TRUE(server.exits_within(20));
  fs::remove_all(f.dir);
}

}  // namespace

TEST(AssembleLink, AcrossTheLinkPlacesTheParticleAsInProcess) { same_task_across_the_link("direct", {}, 0); }

// Through the emulator at a 20 ms round trip (D = 10 ms each way): the
// tasks' references and the readings they close their loops on arrive
// 10 ms late; the pattern is placed as in process all the same.
TEST(AssembleLink, ThroughTheEmulatorsDelayPlacesTheParticleAsInProcess) {
  same_task_across_the_link("delayed", {"--link-delay-ms", "10", "--link-seed", "4"}, 19.5);
}

// The refusals, in one line: a scheme other than none, a --params file, a
// link option without net://, and a task-serve on anything but the simulated board.
TEST(AssembleLink, RefusesWhatItCannotServe) {
  const Files f = files("refusals");
  const std::vector<std::string> base = {"assemble", f.sample, "--targets", f.targets, "-o", (f.dir / "r.json").string()};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return run(a);
  };
  expect_one_line_refusal(with({"--slave", "net://127.0.0.1:1", "--scheme", "wave"}), "--scheme wave", "--scheme none");
  expect_one_line_refusal(with({"--slave", "net://127.0.0.1:1", "--params", f.sample}), "--params", "--preset");
  expect_one_line_refusal(with({"--link-delay-ms", "10"}), "--link-delay-ms", "net://");
  expect_one_line_refusal(run({"task-serve", "--slave", "sim"}), "task-serve --slave sim", "simulated DAQ board");
  fs::remove_all(f.dir);
}
