// The command line at its edges (issue 13): special files refused for what
// they are, capped inputs, bytes from files escaped, write errors seen (a
// full device, a file-size limit), atomic outputs, concurrent writers, the
// exits and single stderr lines of the contract, and channel ids.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>

#include "app/edge/height_file.hpp"
#include "haptics/devices/operators.hpp"
#include "haptics/session/recording.hpp"
#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/json.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "physics/params/params.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/common/file_error_of.hpp"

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
  // `telenano ARGS` with its stdout on /dev/full.
  Result run_to_full(const std::string& args) {
    return test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && (" +
                               test_cli::shell_quote(TELENANO_BINARY) + " " + args + " > /dev/full)");
  }
  // `telenano ARGS` under a file-size limit of `blocks` (sh: 512-byte blocks).
  Result run_limited(int blocks, const std::string& args) {
    return test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && ulimit -f " +
                               std::to_string(blocks) + " && " + test_cli::shell_quote(TELENANO_BINARY) + " " + args);
  }
  // A refusal whose stderr line has no byte a terminal would act on.
  void expect_clean_refusal(const std::string& args, const std::string& needle) {
    const Result r = run(args);
    test_cli::expect_one_line_refusal(r, args, needle);
    for (char c : r.err) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << args << ": " << r.err;
  }
};

}  // namespace

// Every reader behind a command (height maps, recordings, parameter files,
// operator scripts; target lists in tests/tasks) refuses a folder, a FIFO (at once: a
// blocking open would hang here), a device and a symlink to one; the
// command line says so in one line.
TEST_F(CliEdges, SpecialFilesAreRefusedForWhatTheyAre) {
  ASSERT_EQ(::mkfifo(path("fifo.gwy").c_str(), 0600), 0);
  fs::create_directory(path("folder.gwy"));
  fs::create_symlink("/dev/zero", path("zero.gwy"));
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& p : {path("folder.gwy"), path("fifo.gwy"), std::string("/dev/zero"), path("zero.gwy")}) {
    const std::string kind = p == path("folder.gwy") ? "is a directory" : p == path("fifo.gwy") ? "is a FIFO"
                                                                                              : "character device";
    EXPECT_NE(test_util::file_error_of([&] { edge::load_height_file(p); }).find(kind), std::string::npos) << p;
    EXPECT_NE(test_util::file_error_of([&] { haptics::read_recording(p); }).find(kind), std::string::npos) << p;
    EXPECT_NE(test_util::file_error_of([&] { physics::load_params(p); }).find(kind), std::string::npos) << p;
    EXPECT_NE(test_util::file_error_of([&] { haptics::read_operator_csv(p); }).find(kind), std::string::npos) << p;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10)) << "something waited on a FIFO";
  expect_refused("info folder.gwy", "is a directory");
  expect_refused("replay folder.gwy", "is a directory");  // was exit 1
  expect_refused("tribology /dev/urandom", "is a character device");  // was six lines of binary
}

TEST_F(CliEdges, InputsAreCappedAndParamFilesMustBeUtf8) {
  // 100 000 keys, 1.1 MB: refused at once (it took 80 s to be refused).
  std::string big = "{\"values\": {";
  for (int k = 0; k < 100000; ++k) big += (k ? ",\"k" : "\"k") + std::to_string(k) + "\": 1";
  write("big.json", big + "}}");
  EXPECT_THROW(physics::load_params(path("big.json")), FileError);
  write("latin1.json", "{\"values\": {\"tip_radius_m\": 2e-8}, \"notes\": [\"2 \xB5m\"]}");
  try {
    physics::load_params(path("latin1.json"));
    ADD_FAILURE() << "a Latin-1 parameter file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid UTF-8"), std::string::npos) << e.what();
  }
  expect_refused("contact --params big.json", "a parameter file can need");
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
  for (const std::string args : {"info s.gwy", "--help"}) {
    const Result r = run_to_full(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("cannot write the result to standard output: No space left on device"), std::string::npos)
        << args << ": " << r.err;
  }
}

// Outputs on a full device or past a file-size limit (ulimit -f, in 512-byte
// blocks): exit 2, one line, and no stub left where the file should be.
TEST_F(CliEdges, WriteErrorsAreSeenAndLeaveNoStub) {
  sample("s.gwy", "--pixels 256 --noise-m 1e-9");
  const std::vector<std::string> commands = {
      "teleop --scenario touch-si -o out.csv",
      "force-curve --preset thesis-6.3.4 --model dmt -o out.csv",
      "stage-step --preset thesis-6.3.4 -o out.csv",
      "push --preset thesis-7.5.4 --distance-m 0.2e-6 -o out.csv",
      "sample particles --pixels 128 -o out.csv",
      "sample particles --pixels 256 --noise-m 1e-9 -o out.png",
      "convert s.gwy out.tif --channel 0",
      "convert s.gwy out.gsf --channel 0",
      "train run approach -o out.csv",
  };
  for (const auto& args : commands) {
    const Result r = run_limited(4, args);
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
  const Result r = run_limited(40, "convert d.gwy d.gwy --level plane");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(test_cli::slurp(dir_ / "d.gwy"), before);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.path().filename() != "d.gwy";
  EXPECT_EQ(files, 0u) << "a temporary file was left";
}

// Four converts to one path at once (four different outputs of one scan),
// twice: the result is always one of the four conversions, whole, and reads.
TEST_F(CliEdges, ConcurrentConvertsToOnePathNeverTear) {
  sample("w.gwy", "--pixels 96");
  const core::AfmFile scan = io::read_gwy(path("w.gwy"));
  const std::vector<std::string> options = {"--channel 0", "--channel 1", "--channel 0 --level plane",
                                            "--channel 1 --level rows"};
  std::vector<std::vector<std::uint8_t>> expected;
  for (const auto& o : options) {
    core::HeightMap m = scan.channels.at(o.find("channel 1") != std::string::npos ? 1 : 0);
    if (o.find("plane") != std::string::npos) core::level_plane(m);
    if (o.find("rows") != std::string::npos) core::level_rows_median(m);
    expected.push_back(io::gsf_bytes(m));
  }
  const std::string bin = test_cli::shell_quote(TELENANO_BINARY);
  for (int round = 0; round < 2; ++round) {
    std::string line = "cd " + test_cli::shell_quote(dir_.string()) + " && { ";
    for (const auto& o : options) line += bin + " convert w.gwy same.gsf " + o + " >/dev/null & ";
    line += "wait; }";
    ASSERT_EQ(test_cli::run_shell(line).status, 0);
    const std::string got = test_cli::slurp(dir_ / "same.gsf");
    const bool one_of =
        std::any_of(expected.begin(), expected.end(), [&](const auto& e) { return std::string(e.begin(), e.end()) == got; });
    EXPECT_TRUE(one_of) << "round " << round << ": a torn file of " << got.size() << " bytes";
    EXPECT_NO_THROW(io::read_gsf(path("same.gsf")));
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

// Under `ulimit -v 300000` every command failed in the dynamic loader
// (exit 127, ~500 MB of address space to start); the front command
// line now starts and works within it.
TEST_F(CliEdges, TheFrontRunsUnderA300MbAddressSpaceLimit) {
  sample("s.gwy");
  const Result r = test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && ulimit -v 300000 && " +
                                       test_cli::shell_quote(TELENANO_BINARY) + " info s.gwy");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).find("format")->as_string(), "gwy");
}

// The siblings under the same limit (issue 13): telenano-render starts, but
// an offscreen GL context does not fit (Mesa crashed in its shader compiler,
// SIGSEGV), so a snapshot is refused in one line before it; a file claiming
// 10^12 samples is refused for what it is; telenano-gui cannot even be loaded
// (exit 127 from the dynamic loader), so the front refuses in one line. The
// render sibling also hung at exit in OpenBLAS (a worker thread retrying its
// buffer for ever; also when started directly): each run is under
// `timeout 120`, a hang would be exit 124.
TEST_F(CliEdges, TheSiblingsRefuseInOneLineUnderA300MbAddressSpaceLimit) {
  write("huge.gsf", std::string("Gwyddion Simple Field 1.0\nXRes = 1000000\nYRes = 1000000\n") +
                        std::string("\0\0\0\0", 4));
  auto limited = [&](const std::string& args) {
    return test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) + " && ulimit -v 300000 && " +
                               "env -u DISPLAY -u WAYLAND_DISPLAY timeout 120 " + test_cli::shell_quote(TELENANO_BINARY) +
                               " " + args);
  };
  test_cli::expect_one_line_refusal(limited("snapshot --sample particles --pixels 32 -o p.png"), "snapshot",
                                    "not enough address space for the offscreen OpenGL renderer");
  EXPECT_FALSE(fs::exists(path("p.png")));
  test_cli::expect_one_line_refusal(limited("snapshot huge.gsf -o p.png"), "snapshot huge.gsf",
                                    "huge.gsf: at byte 26: resolution 1000000x1000000 exceeds the limit");
  test_cli::expect_one_line_refusal(limited("gui huge.gsf"), "gui huge.gsf",
                                    "is below the 320 MiB that telenano-gui needs to load");
  // telenano-render started directly (no OPENBLAS_NUM_THREADS from the front) ends too.
  const std::string render = (fs::path(TELENANO_BINARY).parent_path() / "telenano-render").string();
  const Result direct = test_cli::run_shell("cd " + test_cli::shell_quote(dir_.string()) +
                                            " && ulimit -v 300000 && env -u OPENBLAS_NUM_THREADS timeout 120 " +
                                            test_cli::shell_quote(render) + " snapshot huge.gsf -o p.png");
  test_cli::expect_one_line_refusal(direct, "telenano-render snapshot huge.gsf", "exceeds the limit");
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
  EXPECT_EQ(io::read_gwy(path("l.gwy")).channels.at(0).channel_id, 3);  // /3/data, as in the input
  expect_refused("convert " + landscape + " l.gsf --channel id:0", "0 (id:3)");
}

namespace {

// CRC-32 of PNG chunks (ISO 3309), to keep an edited header valid.
std::uint32_t png_crc(const std::string& bytes, std::size_t at, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = at; i < at + n; ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}

void put_be32(std::string& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + std::size_t(k)] = char(v >> (24 - 8 * k));
}

// The PNG with an IHDR claiming 1 000 000 x 1 000 000 pixels (CRC made valid).
std::string png_claiming_a_huge_size(std::string b) {
  put_be32(b, 16, 1000000), put_be32(b, 20, 1000000);  // width, height after "\x89PNG....\0\0\0\rIHDR"
  put_be32(b, 29, png_crc(b, 12, 17));                 // over "IHDR" and its 13 bytes
  return b;
}

// The little-endian TIFF (telenano writes "II") with its first IFD's
// ImageWidth and ImageLength set to 1 000 000 (as LONG).
std::string tiff_claiming_a_huge_size(std::string b) {
  auto le = [&](std::size_t at, int n) {
    std::uint32_t v = 0;
    for (int k = n - 1; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(b[at + std::size_t(k)]);
    return v;
  };
  EXPECT_EQ(b.substr(0, 2), "II");
  const std::size_t ifd = le(4, 4), entries = le(ifd, 2);
  for (std::size_t e = 0; e < entries; ++e) {
    const std::size_t at = ifd + 2 + 12 * e;
    const std::uint32_t tag = le(at, 2);
    if (tag != 256 && tag != 257) continue;
    b[at + 2] = 4, b[at + 3] = 0;  // type LONG, count 1, value 1e6
    b[at + 4] = 1, b[at + 5] = b[at + 6] = b[at + 7] = 0;
    for (int k = 0; k < 4; ++k) b[at + 8 + std::size_t(k)] = char(1000000u >> (8 * k));
  }
  return b;
}

}  // namespace

// A damaged height image (truncated, its signature broken, a header claiming
// 10^12 pixels) read by `info` or `convert`: exit 2, one line naming the file
// and the decoder's reason, nothing on stdout, nothing at the output path (no
// temporary either).
TEST_F(CliEdges, DamagedPngAndTiffAreOneLineRefusalsThatWriteNothing) {
  sample("s.gwy");
  for (const std::string& ext : std::vector<std::string>{"png", "tif"}) {
    ASSERT_EQ(run("convert s.gwy good." + ext + " --channel 0").status, 0);
    const std::string good = test_cli::slurp(path("good." + ext));
    const std::string sidecar = test_cli::slurp(path("good." + ext + ".json"));
    std::string bad_header = good;
    bad_header[1] = 'X', bad_header[2] = 'X';
    const std::vector<std::pair<std::string, std::string>> damaged = {
        {"truncated", good.substr(0, good.size() / 2)},
        {"header", bad_header},
        {"huge", ext == "png" ? png_claiming_a_huge_size(good) : tiff_claiming_a_huge_size(good)},
    };
    for (const auto& [kind, bytes] : damaged) {
      const std::string name = kind + "." + ext;
      write(name, bytes);
      write(name + ".json", sidecar);
      for (const std::string& command : {"info " + name, "convert " + name + " out.gsf"}) {
        SCOPED_TRACE(command);
        const Result r = run(command);
        test_cli::expect_one_line_refusal(r, command, name + ": ");
        // The line says why beyond the file's name (the decoder's words).
        EXPECT_GT(r.err.size(), r.err.find(name + ": ") + name.size() + 12) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
      }
    }
  }
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().rfind("out", 0), std::string::npos)
        << entry.path() << ": an output (or its temporary) was left";
}
