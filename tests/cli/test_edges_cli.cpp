// The command line at its edges (issue 13): special files refused for what
// they are, capped inputs, bytes from files escaped, write errors seen (a
// full device, a file-size limit), atomic outputs, concurrent writers, the
// exits and single stderr lines of the contract, and channel ids.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "physics/core/json.hpp"
#include "tests/common/cli_run.hpp"

using namespace telenano;
using test_cli::Result;
namespace fs = std::filesystem;

namespace {

const std::string kExternal = TELENANO_SHARED_DIR "/samples/external/";

class CliEdges : public test_cli::FolderTest {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) { std::ofstream(path(name), std::ios::binary) << text; }
  void sample(const std::string& name, const std::string& options = "--pixels 32") {
    const Result r = run("sample particles -o " + name + " " + options);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // A refusal whose stderr line has no byte a terminal would act on.
  void expect_clean_refusal(const std::string& args, const std::string& needle) {
    const Result r = run(args);
    test_cli::expect_one_line_refusal(r, args, needle);
    for (char c : r.err) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << args << ": " << r.err;
  }
};

}  // namespace

TEST_F(CliEdges, SpecialFilesAreRefusedForWhatTheyAre) {
  ASSERT_EQ(::mkfifo(path("fifo.gwy").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo(path("fifo.json").c_str(), 0600), 0);
  fs::create_directory(path("folder.gwy"));
  fs::create_symlink("/dev/zero", path("zero.gwy"));
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused("info folder.gwy", "is a directory");
  expect_refused("info fifo.gwy", "is a FIFO");
  expect_refused("info /dev/zero", "is a character device");
  expect_refused("info zero.gwy", "is a character device");
  expect_refused("replay folder.gwy", "is a directory");
  expect_refused("replay /dev/zero", "is a character device");
  expect_refused("contact --params fifo.json", "is a FIFO");
  expect_refused("contact --params /dev/zero", "is a character device");
  expect_refused("teleop --scenario touch-si --operator /dev/zero -o t.csv", "is a character device");
  expect_refused("tribology /dev/urandom", "is a character device");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30)) << "something waited on a FIFO";
}

TEST_F(CliEdges, InputsAreCappedAndParamFilesMustBeUtf8) {
  // 100 000 keys, 1.1 MB: refused at once (it took 80 s to be refused).
  std::string big = "{\"values\": {";
  for (int k = 0; k < 100000; ++k) big += (k ? ",\"k" : "\"k") + std::to_string(k) + "\": 1";
  write("big.json", big + "}}");
  expect_refused("contact --params big.json", "a parameter file can need");
  write("latin1.json", "{\"values\": {\"tip_radius_m\": 2e-8}, \"notes\": [\"2 \xB5m\"]}");
  expect_refused("contact --params latin1.json", "invalid UTF-8");
}

TEST_F(CliEdges, BytesFromFilesAreEscapedInErrors) {
  if (!fs::exists(kExternal + "crashers")) GTEST_SKIP() << "no shared crashers";
  expect_clean_refusal("info " + kExternal + "crashers/twoline_file_landscape_byte14.gwy", "GwyContain\\nr");
  expect_clean_refusal("info " + kExternal + "crashers/escape_file_landscape_bytes8-11.gwy", "\\x1b[2J");
}

// Every command's JSON result is part of the contract: when it cannot be
// printed (stdout on a full device) the command fails, saying so once.
TEST_F(CliEdges, AResultThatCannotBePrintedIsAFailure) {
  sample("s.gwy");
  for (const std::string args : {"info s.gwy", "version", "--help", "scaling --preset thesis-6.3.4"}) {
    const Result r = run(args + " > /dev/full");
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("cannot write the result to standard output: No space left on device"), std::string::npos)
        << args << ": " << r.err;
  }
}

// Outputs on a full device or past a file-size limit (ulimit -f, in 512-byte
// blocks): exit 2, one line, and no stub left where the file should be.
TEST_F(CliEdges, WriteErrorsAreSeenAndLeaveNoStub) {
  sample("s.gwy", "--pixels 64");
  const std::vector<std::string> commands = {
      "teleop --scenario touch-si -o out.csv",
      "force-curve --preset thesis-6.3.4 --model dmt -o out.csv",
      "stage-step --preset thesis-6.3.4 -o out.csv",
      "push --preset thesis-7.5.4 --distance-m 0.2e-6 -o out.csv",
      "sample particles --pixels 128 -o out.csv",
      "sample particles --pixels 256 --noise-m 1e-9 -o out.png",
      "convert s.gwy out.tif",
      "convert s.gwy out.gsf",
  };
  for (const auto& args : commands) {
    const Result r = test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && ulimit -f 4 && " +
                               test_cli::shell_quote(TELENANO_BINARY) + " " + args);
    test_cli::expect_one_line_refusal(r, args, "write failed");
    EXPECT_FALSE(fs::exists(path("out.csv")) || fs::exists(path("out.png")) || fs::exists(path("out.tif")) ||
                 fs::exists(path("out.gsf")))
        << args << ": a partial output was left";
  }
  const Result full = run("teleop --scenario touch-si -o /dev/full");
  test_cli::expect_one_line_refusal(full, "teleop -o /dev/full", "No space left on device");
}

// convert d.gwy d.gwy under a file-size limit cut d.gwy from 66 KB to 32 KB.
TEST_F(CliEdges, AFailedConversionKeepsTheOldFile) {
  sample("d.gwy", "--pixels 64");
  const auto before = test_cli::slurp(dir_ / "d.gwy");
  const Result r = test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && ulimit -f 40 && " +
                             test_cli::shell_quote(TELENANO_BINARY) + " convert d.gwy d.gwy --level plane");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(test_cli::slurp(dir_ / "d.gwy"), before);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.path().filename() != "d.gwy";
  EXPECT_EQ(files, 0u) << "a temporary file was left";
}

// Four converts to one path at once, a few rounds: the result is always one
// of the four conversions, whole, and info reads it.
TEST_F(CliEdges, ConcurrentConvertsToOnePathNeverTear) {
  std::vector<std::string> expected;
  for (int w = 0; w < 4; ++w) {
    sample("w" + std::to_string(w) + ".gwy", "--pixels " + std::to_string(48 + 24 * w) + " --seed " + std::to_string(w));
    ASSERT_EQ(run("convert w" + std::to_string(w) + ".gwy one" + std::to_string(w) + ".gsf --channel 0").status, 0);
    expected.push_back(test_cli::slurp(dir_ / ("one" + std::to_string(w) + ".gsf")));
  }
  const std::string bin = test_cli::shell_quote(TELENANO_BINARY);
  for (int round = 0; round < 3; ++round) {
    std::string line = "cd " + test_cli::shell_quote(dir_.string()) + " && ";
    for (int w = 0; w < 4; ++w)
      line += bin + " convert w" + std::to_string(w) + ".gwy same.gsf --channel 0 >/dev/null & ";
    line += "wait";
    ASSERT_EQ(test_cli::run_shell(line).status, 0);
    const std::string got = test_cli::slurp(dir_ / "same.gsf");
    EXPECT_TRUE(std::find(expected.begin(), expected.end(), got) != expected.end()) << "round " << round << ": torn";
    EXPECT_EQ(run("info same.gsf").status, 0);
  }
}

TEST_F(CliEdges, TheContractsExitsAndSingleLines) {
  sample("two.gwy");  // a scan and its true surface: two channels
  // The note about the channel is not printed when the write fails.
  expect_refused("convert two.gwy /proc/x.gsf", "/proc/x.gsf");
  expect_refused("stage-step --preset thesis-6.3.4 --step-m 0 -o s.csv", "0 is no step");
  expect_refused("sample particles --pixels 32, -o p.gwy", "empty item");
  expect_refused("snapshot --sample particles --pixels 32 --msaa 3 -o p.png", "not one of 0, 2, 4, 8");
  write("line.json", R"({"line_m": [[8e-6, 20e-6], [22e-6, 20e-6]], "count": 4})");
  expect_refused("assemble --sample particles --targets line.json --images /proc/imgs -o r.json", "/proc/imgs");
  const Result help = run("bench --help");
  EXPECT_EQ(help.status, 0);
  std::size_t names = 0;
  for (std::size_t at = help.out.find("  NAME"); at != std::string::npos; at = help.out.find("  NAME", at + 1)) ++names;
  EXPECT_EQ(names, 1u) << help.out;
  const Result bench = test_cli::run_shell("TMPDIR=/proc/x " + test_cli::shell_quote(TELENANO_BINARY) + " bench io --quick");
  test_cli::expect_one_line_refusal(bench, "TMPDIR=/proc/x bench io", "no usable temporary folder");
}

// A dynamic force curve of a 10 MHz, Q = 1e6 cantilever rings for hours of
// integration: refused, saying why, within the work budget.
TEST_F(CliEdges, UnboundedWorkIsRefusedWithTheReason) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused(
      "force-curve --preset thesis-6.3.4 --mode dynamic --set cantilever_resonance_Hz=1e7,cantilever_quality_factor=1e6 "
      "-o c.csv",
      "oscillation periods");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
  EXPECT_FALSE(fs::exists(path("c.csv")));
}

TEST_F(CliEdges, ChannelIdsTravelThroughInfoAndConvert) {
  const std::string landscape = kExternal + "file_landscape.gwy";
  if (!fs::exists(landscape)) GTEST_SKIP() << "no " << landscape;
  const Result info = run("info " + landscape);
  ASSERT_EQ(info.status, 0) << info.err;
  const json::Value channel = json::parse(info.out).find("channels")->as_array().at(0);
  EXPECT_EQ(channel.find("index")->as_number(), 0);
  EXPECT_EQ(channel.find("id")->as_number(), 3);
  const Result by_id = run("convert " + landscape + " l.gwy --channel id:3");
  ASSERT_EQ(by_id.status, 0) << by_id.err;
  EXPECT_EQ(json::parse(by_id.out).find("ids")->as_array().at(0).as_number(), 3);
  EXPECT_EQ(json::parse(run("info l.gwy").out).find("channels")->as_array().at(0).find("id")->as_number(), 3);
  expect_refused("convert " + landscape + " l.gsf --channel id:0", "0 (id:3)");
  expect_refused("convert " + landscape + " l.gsf --channel 1", "has 1 channel");
}
