// The rig on the command line (docs/rig.md): `rig check`, `rig-sim` (its
// line, SIGTERM), `teleop --slave comedi:sim | nanonis://...` against the
// in-process simulation, the calibrations recovering hidden values through
// rig-sim, a calibration saved and applied, and the faults a user meets:
// the server killed mid-run, SIGINT. Loopback only; every wait is bounded.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <thread>

#include "haptics/nanonis/client.hpp"
#include "haptics/nanonis/functions.hpp"
#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

namespace telenano::test_cli {
namespace {

using namespace std::chrono_literals;
namespace fn = nanonis::fn;

// `telenano rig-sim --nanonis-port 0 ...` in the background: its JSON line
// read (within 10 s), SIGTERM and a bounded wait at the end.
class RigSim {
 public:
  explicit RigSim(std::vector<std::string> extra = {}) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      std::vector<std::string> args = {TELENANO_BINARY, "rig-sim", "--nanonis-port", "0"};
      args.insert(args.end(), extra.begin(), extra.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(TELENANO_BINARY, argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    std::string line;
    const auto start = std::chrono::steady_clock::now();
    char c;
    while (std::chrono::steady_clock::now() - start < 10s && ::read(fds[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(fds[0]);
    line_ = json::parse(line, "rig-sim's line");
    port_ = static_cast<int>(line_.find("nanonis_port")->as_number());
  }
  ~RigSim() { stop(); }
  int port() const { return port_; }
  const json::Value& line() const { return line_; }
  std::string url() const { return "nanonis://127.0.0.1:" + std::to_string(port_); }
  // SIGTERM, then the exit status (-1 if it did not end within 5 s; then SIGKILL).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, signal);
    const auto start = std::chrono::steady_clock::now();
    int st = 0;
    while (::waitpid(pid_, &st, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() - start > 5s) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &st, 0);
        pid_ = -1;
        return status_ = -1;
      }
      std::this_thread::sleep_for(10ms);
    }
    pid_ = -1;
    return status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0, status_ = 0;
  json::Value line_;
};

double number(const json::Value& v, const char* key) {
  const json::Value* f = v.find(key);
  return f && f->is_number() ? f->as_number() : NAN;
}

class RigCli : public FolderTest {
 protected:
  // A wall-clock teleoperation over a fresh rig-sim, run again (at most 3 runs)
  // while the loop's watchdog tripped: a wake 5 periods late is the machine
  // stalling (2 cores shared by several builds), not the link (the loop renders
  // the local model and never waits on TCP). Such a run must still have failed
  // safe: its slave retreated on the loop's request, which is checked here.
  Result teleop_over_rig_sim(std::optional<RigSim>& sim, const std::string& args) {
    Result r;
    for (int attempt = 0; attempt < 3; ++attempt) {
      sim.reset();
      sim.emplace();
      // A 50 ms watchdog (not 5): the test measures the force over the link
      // while ctest runs other tests beside it on 2 cores; the watchdog and
      // the retreat it asks for have their own tests (loop, Nanonis faults).
      r = run("teleop " + args + " --watchdog-periods 50 --slave " + sim->url() + " -o log.csv");
      if (r.status != 0) return r;
      const json::Value j = json::parse(r.out);
      if (number(*j.find("faults"), "watchdog") == 0) return r;
      const json::Value& s = *j.find("slave");
      EXPECT_TRUE(s.find("retreated")->as_bool()) << r.out;
      EXPECT_EQ(s.find("faults")->as_array().at(0).as_string(), "loop") << r.out;
    }
    return r;
  }
};

TEST_F(RigCli, CheckDescribesTheSimulatedBoardAndItsChannels) {
  const Result r = run("rig check --slave comedi:sim");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("kind")->as_string(), "comedi");
  EXPECT_TRUE(j.find("board")->find("simulated")->as_bool());
  const json::Value& z = *j.find("channels")->find("z_reference");
  EXPECT_EQ(number(z, "subdevice"), 1);
  EXPECT_EQ(number(z, "channel"), 2);
  EXPECT_NEAR(number(z, "resolution_V"), 20.0 / 65535, 1e-12);  // 16 bits over +-10 V
  EXPECT_NEAR(number(z, "resolution_m"), 10e-6 * 20.0 / 65535, 1e-15);
  EXPECT_NEAR(number(*j.find("readings"), "z_m"), 50e-6, 0.1e-6);  // the stage rests at mid-travel
}

TEST_F(RigCli, CheckRefusesAWrongChannelOrATypoInOneLine) {
  std::string text = slurp(std::string(TELENANO_SOURCE_DIR) + "/assets/rigs/thesis-daq-sim.json");
  std::ofstream(dir_ / "bad.json") << std::string(text).replace(text.find("\"z_reference_channel\": 2"), 24,
                                                                  "\"z_reference_channel\": 7");
  expect_refused("rig check --slave comedi:bad.json",
                 "bad.json: key 'z_reference_channel' = 7: subdevice 1 of sim (simulated 16-bit DAQ (thesis rig)) "
                 "(analog output) has no channel 7 (it has 0..3)");
  std::ofstream(dir_ / "typo.json") << std::string(text).replace(text.find("\"ao_range\""), 10, "\"ao_rnage\"");
  expect_refused("rig check --slave comedi:typo.json", "did you mean 'ao_range'?");
  expect_refused("rig check --slave sim", "no rig to check");
  expect_refused("rig check --slave comedi:", "comedi: needs a rig file or sim");
}

// teleop's --slave takes the rigs and the network link's net:// alike: each
// text goes to its own route, and what does not fit is one line.
TEST_F(RigCli, TeleopSlaveTextsGoToTheirRoutes) {
  // net:// is the link's (nothing listens on port 1: its connect error).
  expect_refused("teleop --scenario touch-si --slave net://127.0.0.1:1 -o log.csv", "cannot connect to 127.0.0.1:1");
  expect_refused("teleop --scenario touch-si --slave net://127.0.0.1:1 --dry-run -o log.csv",
                 "--dry-run and --rig-set apply to a rig, not to net://");
  expect_refused("teleop --scenario touch-si --slave bogus -o log.csv", "expected sim | comedi:RIG.json");
  expect_refused("teleop --scenario touch-si --dry-run -o log.csv", "--dry-run applies to a hardware slave");
  // --rig-set's keys are the parameter set's: a typo is named (it read a
  // destroyed JSON object once: bad_alloc, exit 1).
  expect_refused("teleop --scenario touch-si --slave comedi:sim --rig-set nope=1 -o log.csv", "--rig-set: unknown key 'nope'");
}

TEST_F(RigCli, RigSimPrintsItsLineAndStopsOnSigterm) {
  RigSim sim;
  EXPECT_GT(sim.port(), 0);
  EXPECT_EQ(sim.line().find("bind")->as_string(), "127.0.0.1");
  EXPECT_EQ(number(*sim.line().find("signals"), "Z (m)"), 2);
  {
    nanonis::Client c("127.0.0.1", sim.port(), 2.0);
    EXPECT_EQ(c.call<fn::SignalsNamesGet>({}).names.size(), 128u);
  }
  EXPECT_EQ(sim.stop(SIGTERM), 0);
}

// touch-si's steady force ratio on the in-process simulator.
double in_process_ratio() {
  const Result r = run_line("teleop --scenario touch-si -o /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_EQ(j.find("slave"), nullptr);  // the in-process run says nothing new
  return number(j, "steady_force_ratio");
}

TEST_F(RigCli, TeleopOnTheSimulatedDaqMatchesTheInProcessRun) {
  const double reference = in_process_ratio();
  const Result r = run("teleop --scenario touch-si --slave comedi:sim -o log.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_TRUE(std::isfinite(number(j, "contact_time_s")));
  // Within 10 % of the in-process simulation (issue 14).
  EXPECT_NEAR(number(j, "steady_force_ratio") / reference, 1.0, 0.10);
  const json::Value& s = *j.find("slave");
  EXPECT_EQ(s.find("kind")->as_string(), "comedi");
  EXPECT_EQ(number(s, "latency_ms_p50"), 0.04);  // four 10 us conversions
  EXPECT_TRUE(s.find("faults")->as_array().empty());
  EXPECT_EQ(number(*j.find("faults"), "slave"), 0);
}

TEST_F(RigCli, TeleopOverNanonisMatchesTheInProcessRun) {
  const double reference = in_process_ratio();
  std::optional<RigSim> sim;
  const Result r = teleop_over_rig_sim(sim, "--scenario touch-si");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_TRUE(std::isfinite(number(j, "contact_time_s")));
  EXPECT_NEAR(number(j, "steady_force_ratio") / reference, 1.0, 0.10);
  const json::Value& s = *j.find("slave");
  EXPECT_EQ(s.find("kind")->as_string(), "nanonis");
  EXPECT_GT(number(s, "io_rate_hz"), 200);
  EXPECT_GT(number(s, "latency_ms_p50"), 0);
  EXPECT_LT(number(s, "latency_ms_p99"), 100);
  // The model stayed in step: its rms force error below the deflection noise's 13 nN p-p... within 50 nN.
  EXPECT_LT(number(s, "model_force_rms_error_N"), 50e-9);
  EXPECT_TRUE(s.find("faults")->as_array().empty()) << r.out;
  // Closed: z backed off by 2 um, the tip well above the surface (at Z = -1 um).
  nanonis::Client c("127.0.0.1", sim->port(), 2.0);
  EXPECT_GT(c.call<fn::ZPosGet>({}).value, -1e-6 + 1.5e-6);
}

TEST_F(RigCli, TheServerKilledMidRunIsALatchedSlaveFault) {
  // Run again (at most 3 runs) while the loop's watchdog tripped before the
  // kill, as teleop_over_rig_sim does: such a run retreated on the loop's
  // fault (checked) and never saw the server die.
  for (int attempt = 0; attempt < 3; ++attempt) {
    SCOPED_TRACE("run " + std::to_string(attempt + 1));
    RigSim sim;
    // A 50 ms watchdog, as teleop_over_rig_sim: other tests run beside this one.
    const std::string cmd = "teleop --scenario touch-si --duration-s 5 --watchdog-periods 50 --slave " + sim.url() + " -o log.csv";
    std::thread killer([&] {
      std::this_thread::sleep_for(4500ms);  // past the approach (1 um at 1 um/s), inside the loop
      ::kill(sim.pid(), SIGKILL);
    });
    const Result r = run(cmd);
    killer.join();
    sim.stop();
    ASSERT_EQ(r.status, 0) << r.err;
    const json::Value j = json::parse(r.out);
    const json::Value& s = *j.find("slave");
    const auto& faults = s.find("faults")->as_array();
    ASSERT_FALSE(faults.empty()) << r.out;
    if (faults[0].as_string() == "loop" && number(*j.find("faults"), "watchdog") > 0 && attempt < 2) {
      EXPECT_TRUE(s.find("retreated")->as_bool()) << r.out;
      continue;
    }
    EXPECT_GT(number(*j.find("faults"), "slave"), 0) << r.out;
    EXPECT_TRUE(faults[0].as_string() == "link_lost" || faults[0].as_string() == "reply_late") << r.out;
    return;
  }
}

// SIGINT and SIGTERM during a teleoperation: the loop stops, the command
// unwinds and the slave's close backs z off (each run bounded by 15 s).
TEST_F(RigCli, SigintAndSigtermStopTeleopAndBackOff) {
  for (const char* signal : {"INT", "TERM"}) {
    SCOPED_TRACE(signal);
    RigSim sim;
    const std::string line = "cd " + shell_quote(dir_.string()) + " && (" + shell_quote(TELENANO_BINARY) +
                             " teleop --scenario touch-si --duration-s 30 --slave " + sim.url() +
                             " -o log.csv & p=$!; sleep 5; kill -" + signal + " $p; wait $p)";
    const auto start = std::chrono::steady_clock::now();
    const Result r = run_shell(line);
    EXPECT_LT(std::chrono::steady_clock::now() - start, 15s);
    // Inside the loop: it stops early and says so.
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("stopped early by SIGINT/SIGTERM"), std::string::npos) << r.out.substr(0, 300);
    nanonis::Client c("127.0.0.1", sim.port(), 2.0);
    EXPECT_GT(c.call<fn::ZPosGet>({}).value, -1e-6 + 1.5e-6);  // backed off, well above the surface
  }
}

TEST_F(RigCli, CalibrationsRecoverHiddenValuesThroughRigSim) {
  {
    RigSim sim({"--set", "cantilever_stiffness_N_per_m=2"});
    const Result r = run("calibrate spring-constant --slave " + sim.url() + " -o cal.json");
    ASSERT_EQ(r.status, 0) << r.err;
    const json::Value j = json::parse(r.out);
    EXPECT_NEAR(number(j, "k_c_N_per_m") / 2.0, 1.0, 0.05) << r.out.substr(0, 400);  // issue 14: within 5 %
    EXPECT_GT(number(j, "k_c_uncertainty_N_per_m"), 0);
  }
  {
    RigSim sim({"--set", "deflection_sensitivity_m_per_V=0.05e-6"});
    const Result r = run("calibrate deflection --slave " + sim.url() + " -o cal.json --cantilever lever-7");
    ASSERT_EQ(r.status, 0) << r.err;
    const json::Value j = json::parse(r.out);
    EXPECT_NEAR(number(j, "S_m_per_V") / 0.05e-6, 1.0, 0.02) << r.out.substr(0, 400);  // within 2 %
    EXPECT_TRUE(std::isfinite(number(j, "V_off_V")));
  }
  // Both saved in one file, with the date and the cantilever, and applied.
  const json::Value cal = json::parse_file((dir_ / "cal.json").string());
  EXPECT_EQ(cal.find("cantilever")->as_string(), "lever-7");
  EXPECT_FALSE(cal.find("date")->as_string().empty());
  EXPECT_NEAR(number(*cal.find("values"), "cantilever_stiffness_N_per_m"), 2.0, 0.1);
  RigSim sim;
  const Result r = run("rig check --slave '" + sim.url() + "?cal=cal.json'");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  EXPECT_NEAR(number(*j.find("cantilever"), "k_c_N_per_m"), 2.0, 0.1);
  EXPECT_NEAR(number(*j.find("bridge"), "S_m_per_V"), 0.05e-6, 1e-9);
  EXPECT_EQ(j.find("calibration")->find("file")->as_string(), "cal.json");
}

TEST_F(RigCli, StageCalibrationOnTheSimulatedDaqAgainstFig317) {
  const Result r = run("calibrate stage --slave comedi:sim");
  ASSERT_EQ(r.status, 0) << r.err;
  const json::Value j = json::parse(r.out);
  for (const char* axis : {"x", "y", "z"}) {
    const json::Value& a = *j.find(axis);
    // Fig. 3.17: 25 ms (x, y), 20 ms (z); the simulated stage within 4 ms.
    EXPECT_NEAR(number(a, "settling_time_s"), number(a, "thesis_settling_time_s"), 4e-3) << axis;
    EXPECT_LT(number(a, "overshoot"), 0.05) << axis;
  }
}

TEST_F(RigCli, DryRunLogsTheWritesOnStderr) {
  const Result r = run("teleop --scenario touch-si --duration-s 0.05 --slave comedi:sim --dry-run -o log.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.rfind("t_s,target,value,unit\n", 0), 0u) << r.err.substr(0, 200);
  EXPECT_NE(r.err.find(",ao1.2,"), std::string::npos);
  const json::Value j = json::parse(r.out);
  bool noted = false;
  for (const auto& n : j.find("notes")->as_array()) noted = noted || n.as_string().find("dry run") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace
}  // namespace telenano::test_cli
