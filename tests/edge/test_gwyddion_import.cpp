// Vendor formats through the Gwyddion program, and Gwyddion's view of the
// files telenano writes. Skipped (with a message) where Gwyddion or the shared
// samples are absent; the "not installed" and timeout paths run everywhere.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <optional>
#include <thread>

#include "app/edge/gwyddion_import.hpp"
#include "app/edge/height_file.hpp"
#include "app/edge/subprocess.hpp"
#include "physics/core/error.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "tests/common/file_error_of.hpp"
#include "tests/common/cli_run.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

namespace {

#define REQUIRE_GWYDDION()                                                              \
  do {                                                                                  \
    if (edge::gwyddion_program().empty()) GTEST_SKIP() << "gwyddion is not installed";   \
  } while (0)

// Sets an environment variable for the scope of a test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string fake_program(const test_util::ScratchDir& dir, const std::string& body) {
  const std::string path = dir.file("fake-gwyddion");
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

// A fake Gwyddion that identifies every file as "fakemod" and runs
// `convert` (sh, with $out the .gwy to write) for --convert-to-gwy.
std::string fake_converter(const test_util::ScratchDir& dir, const std::string& convert) {
  return fake_program(dir, "case \"$1\" in --identify) echo \"$2: Fake (.mdt) [fakemod, 100]\";;\n"
                           "--convert-to-gwy=*) out=\"${1#--convert-to-gwy=}\"; " + convert + ";; esac");
}

std::string error_of(const std::string& path, double timeout_s = 60) {
  return test_util::file_error_of([&] { edge::import_with_gwyddion(path, timeout_s); });
}

}  // namespace

TEST(GwyddionImport, NtMdtBrukerAndJpkFilesLoad) {
  TELENANO_REQUIRE_SAMPLES();
  REQUIRE_GWYDDION();
  const std::string dir = test_util::samples_dir();
  const auto mdt = edge::load_height_file(dir + "/GaAs_map.mdt");
  EXPECT_EQ(mdt.format, "nt-mdt");
  ASSERT_EQ(mdt.channels.size(), 2u);
  EXPECT_EQ(mdt.channels[0].xres, 256);
  EXPECT_EQ(mdt.channels[0].z_unit, "A");
  EXPECT_NEAR(mdt.channels[0].xreal_m, 3.0e-6, 0.01e-6);

  const auto bruker = edge::load_height_file(dir + "/old_bruker.002");
  EXPECT_EQ(bruker.format, "nanoscope");
  ASSERT_EQ(bruker.channels.size(), 1u);
  EXPECT_EQ(bruker.channels[0].xres, 256);
  EXPECT_EQ(bruker.channels[0].yres, 256);
  EXPECT_EQ(bruker.channels[0].z_unit, "m");
  EXPECT_DOUBLE_EQ(bruker.channels[0].xreal_m, 15e-6);

  const auto jpk = edge::load_height_file(dir + "/sample_0.jpk-qi-image");
  EXPECT_EQ(jpk.format, "jpkscan");
  ASSERT_EQ(jpk.channels.size(), 6u);
  for (const auto& c : jpk.channels) {
    EXPECT_EQ(c.xres, 100);
    EXPECT_EQ(c.yres, 100);
    EXPECT_EQ(c.xy_unit, "m");
  }
  EXPECT_EQ(jpk.channels[1].title, "Vertical Deflection");
  EXPECT_EQ(jpk.channels[1].z_unit, "N");
}

TEST(GwyddionImport, GwyddionRecognisesAndConvertsWhatTelenanoWrites) {
  REQUIRE_GWYDDION();
  test_util::ScratchDir dir;
  core::HeightMap m = make_map(12, 7);
  m.metadata["Comment"] = "written by telenano";
  io::write_gwy(m, dir.file("t.gwy"));
  io::write_gsf(m, dir.file("t.gsf"));
  EXPECT_EQ(edge::gwyddion_identify(dir.file("t.gwy")), "gwyfile");
  EXPECT_EQ(edge::gwyddion_identify(dir.file("t.gsf")), "gsffile");

  // Gwyddion's own conversion gives back the same data: exactly for .gwy,
  // the float32 values for .gsf.
  const auto via_gwy = edge::import_with_gwyddion(dir.file("t.gwy"));
  ASSERT_EQ(via_gwy.channels.size(), 1u);
  test_util::expect_same_map(m, via_gwy.channels[0], 0.0);
  EXPECT_EQ(via_gwy.channels[0].metadata.at("Comment"), "written by telenano");
  const auto via_gsf = edge::import_with_gwyddion(dir.file("t.gsf"));
  ASSERT_EQ(via_gsf.channels.size(), 1u);
  const auto& g = via_gsf.channels[0];
  test_util::expect_same_map(m, g, 6e-8);
  for (std::size_t k = 0; k < m.data.size(); ++k) EXPECT_EQ(g.data[k], double(float(m.data[k])));
}

TEST(GwyddionImport, UnknownFilesAndImageFreeFilesAreFileErrors) {
  REQUIRE_GWYDDION();
  test_util::ScratchDir dir;
  test_util::write_bytes(dir.file("junk.xyz"), {'n', 'o', 'p', 'e', '\n'});
  EXPECT_NE(error_of(dir.file("junk.xyz")).find("neither telenano nor Gwyddion recognises"), std::string::npos);
  if (test_util::have_samples()) {
    EXPECT_NE(error_of(test_util::samples_dir() + "/Line0010Point0025.ibw").find("holds no image channel"),
              std::string::npos);
  }
}

TEST(GwyddionImport, SaysHowToInstallGwyddionWhenItIsMissing) {
  ScopedEnv env("TELENANO_GWYDDION", "/nonexistent/gwyddion");
  test_util::ScratchDir dir;
  test_util::write_bytes(dir.file("scan.mdt"), {1, 2, 3});
  const std::string e = error_of(dir.file("scan.mdt"));
  EXPECT_NE(e.find("Gwyddion, which imports vendor formats, is not installed"), std::string::npos) << e;
  EXPECT_NE(e.find("apt-get install gwyddion"), std::string::npos) << e;
}

TEST(GwyddionImport, AHangingGwyddionIsKilledAndItsTempFilesRemoved) {
  test_util::ScratchDir dir;
  test_util::ScratchDir tmp;
  ScopedEnv tmpdir("TMPDIR", tmp.path().string());
  ScopedEnv program("TELENANO_GWYDDION", fake_program(dir, "sleep 30"));
  test_util::write_bytes(dir.file("scan.mdt"), {1, 2, 3});
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = error_of(dir.file("scan.mdt"), 0.3);
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(e.find("Gwyddion did not finish within 0.3 s"), std::string::npos) << e;
  EXPECT_LT(took_s, 5.0);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

TEST(GwyddionImport, AGarbledConversionIsAFileErrorNamingTheInput) {
  test_util::ScratchDir dir;
  // Identifies the file, then "converts" it to bytes that are not a .gwy.
  ScopedEnv program("TELENANO_GWYDDION", fake_converter(dir, "printf 'GWYPjunk' > \"$out\""));
  test_util::write_bytes(dir.file("scan.mdt"), {1, 2, 3});
  const std::string e = error_of(dir.file("scan.mdt"));
  EXPECT_EQ(e.rfind(dir.file("scan.mdt") + ": Gwyddion's conversion of it is unreadable: at byte 4:", 0), 0u) << e;
}

TEST(Subprocess, ReportsExitCodesAndMissingPrograms) {
  test_util::ScratchDir dir;
  const auto ok = edge::run_process({"/bin/sh", "-c", "echo hi; exit 3"}, 10, dir.file("log"));
  EXPECT_TRUE(ok.started);
  EXPECT_EQ(ok.exit_code, 3);
  EXPECT_EQ(edge::last_line_of(dir.file("log")), "hi");
  const auto missing = edge::run_process({"/nonexistent/program"}, 10, dir.file("log"));
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(edge::find_program("sh").empty(), false);
  EXPECT_EQ(edge::find_program("no-such-program-telenano"), "");
}

// ---- A damaged vendor file must not take the machine with it (issue 13) ----

namespace {
const std::string kExternal = TELENANO_SHARED_DIR "/samples/external/";
bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }
pid_t pid_in(const std::string& path) {
  std::ifstream in(path);
  long pid = 0;
  in >> pid;
  return pid_t(pid);
}
// Waits up to `limit_s` for `pred`.
bool within(double limit_s, const std::function<bool()>& pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}
}  // namespace

// Park_20210916_034.tiff with 7 bytes changed: Gwyddion's generic TIFF module
// made a 256 x 524544 field of it (17 s, 2.2 GB, a 1.07 GB temporary file).
// Under the limits it stops within seconds, saying why, and leaves nothing.
TEST(GwyddionImport, TheDamagedParkTiffIsStoppedByTheLimits) {
  REQUIRE_GWYDDION();
  const std::string crasher = kExternal + "crashers/hang_Park_20210916_034_flip12.tiff";
  if (!std::filesystem::exists(crasher)) GTEST_SKIP() << "no " << crasher;
  test_util::ScratchDir tmp;
  ScopedEnv tmpdir("TMPDIR", tmp.path().string());
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = error_of(crasher);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << e;
  EXPECT_EQ(e.rfind(crasher + ": ", 0), 0u) << e;
  EXPECT_NE(e, "");  // refused with a FileError
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
  // As a plain TIFF (what Gwyddion's generic module took it for) it is
  // refused by telenano's own decoder, before allocating 134 M samples.
  try {
    edge::load_height_file(crasher);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& err) {
    EXPECT_NE(std::string(err.what()).find("cannot be held in"), std::string::npos) << err.what();
  }
}

// Gwyddion's reason, not the temporary file it then failed to write.
TEST(GwyddionImport, AFailureSaysWhatGwyddionSaid) {
  REQUIRE_GWYDDION();
  const std::string veeco = kExternal + "Veeco_20160622.003";
  if (!std::filesystem::exists(veeco)) GTEST_SKIP() << "no " << veeco;
  test_util::ScratchDir dir;
  // The first CR LF pairs of the text header become LF, as a text-mode copy does.
  auto bytes = test_util::read_bytes(veeco);
  for (int n = 0; n < 5;) {
    const auto at = std::search(bytes.begin(), bytes.end(), std::begin("\r\n"), std::end("\r\n") - 1);
    if (at == bytes.end()) break;
    bytes.erase(at);
    ++n;
  }
  test_util::write_bytes(dir.file("damaged.003"), bytes);
  const std::string e = error_of(dir.file("damaged.003"));
  EXPECT_NE(e.find("damaged by change of line endings"), std::string::npos) << e;
  EXPECT_EQ(e.find("telenano-gwy-"), std::string::npos) << e;
  EXPECT_EQ(e.find("Cannot write"), std::string::npos) << e;
}

// A conversion that writes far more than its input can hold is stopped by
// the file-size limit (64 MiB + 64 x the input).
TEST(GwyddionImport, ARunawayOutputIsStoppedByTheFileSizeLimit) {
  test_util::ScratchDir dir;
  test_util::ScratchDir tmp;
  ScopedEnv tmpdir("TMPDIR", tmp.path().string());
  ScopedEnv program("TELENANO_GWYDDION", fake_converter(dir, "head -c 100000000 /dev/zero > \"$out\""));
  test_util::write_bytes(dir.file("scan.mdt"), {1, 2, 3});
  const std::string e = error_of(dir.file("scan.mdt"));
  EXPECT_NE(e.find("grew past the " + std::to_string((64u << 20) + 64 * 3) + " bytes"), std::string::npos) << e;
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

// A conversion that is readable but cannot be a scan: refused.
TEST(GwyddionImport, AnImplausibleConversionIsRefused) {
  test_util::ScratchDir dir;
  core::HeightMap absurd = make_map(4, 2048, 1);
  absurd.xreal_m = 1, absurd.yreal_m = 2049;  // the damaged Park TIFF's "image 2049 m tall"
  io::write_gwy(absurd, dir.file("absurd.gwy"));
  ScopedEnv program("TELENANO_GWYDDION", fake_converter(dir, "cp '" + dir.file("absurd.gwy") + "' \"$out\""));
  test_util::write_bytes(dir.file("scan.mdt"), std::vector<std::uint8_t>(100000, 7));
  EXPECT_NE(error_of(dir.file("scan.mdt")).find("larger than any scan"), std::string::npos);
  // 90 000 samples from a 3-byte file: more than it can hold.
  test_util::write_bytes(dir.file("tiny.mdt"), {1, 2, 3});
  io::write_gwy(make_map(300, 300, 2), dir.file("absurd.gwy"));
  EXPECT_NE(error_of(dir.file("tiny.mdt")).find("more than it can hold"), std::string::npos);
}

// telenano stopped (SIGTERM) during an import: Gwyddion's group is killed
// and the temporary folder removed by the handler; stopped by SIGKILL (no
// handler runs): the kernel ends Gwyddion (PR_SET_PDEATHSIG) and the next
// import removes the folder left behind.
TEST(GwyddionImport, StoppingTelenanoStopsGwyddionAndCleansUp) {
  test_util::ScratchDir dir;
  test_util::ScratchDir tmp;
  const std::string fake = fake_program(dir, "echo $$ > '" + dir.file("pid") + "'; exec sleep 30");
  test_util::write_bytes(dir.file("scan.mdt"), {1, 2, 3});
  const std::string env = "TMPDIR=" + test_cli::shell_quote(tmp.path().string()) +
                          " TELENANO_GWYDDION=" + test_cli::shell_quote(fake) + " ";
  for (const char* sig : {"TERM", "KILL"}) {
    std::filesystem::remove(dir.file("pid"));
    // telenano in the background, stopped once Gwyddion runs; the shell
    // reports the exit status.
    const auto r = test_cli::run_shell(env + test_cli::shell_quote(TELENANO_BINARY) + " info " +
                                       test_cli::shell_quote(dir.file("scan.mdt")) + " >/dev/null 2>&1 & t=$!; " +
                                       "for i in $(seq 200); do [ -s " + test_cli::shell_quote(dir.file("pid")) +
                                       " ] && break; sleep 0.02; done; kill -" + sig + " $t; wait $t; echo $?");
    const pid_t gwyddion = pid_in(dir.file("pid"));
    ASSERT_GT(gwyddion, 0) << sig << ": the fake Gwyddion never ran";
    EXPECT_TRUE(within(3, [&] { return !alive(gwyddion); })) << sig << ": Gwyddion outlived telenano";
    EXPECT_EQ(r.out, std::string(sig) == "TERM" ? "143\n" : "137\n") << sig;  // died by the signal
    if (std::string(sig) == "TERM") {
      EXPECT_TRUE(std::filesystem::is_empty(tmp.path())) << "the handler left files";
    }
  }
  // The SIGKILL left its folder; the next import (of anything) removes it.
  EXPECT_FALSE(std::filesystem::is_empty(tmp.path()));
  ScopedEnv tmpdir("TMPDIR", tmp.path().string());
  ScopedEnv program("TELENANO_GWYDDION", fake_program(dir, "echo \"$2: Unknown\"; exit 1"));
  error_of(dir.file("scan.mdt"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

// WSxM headers in Latin-1: "X Amplitude: 2 \xB5m" comes back from Gwyddion
// 2.62 as 2 nm; AFMReader's own test expects 2 um. Corrected, with a warning.
TEST(GwyddionImport, WsxmLatin1MicroIsCorrected) {
  REQUIRE_GWYDDION();
  const std::string stp = kExternal + "sample_1_um_scale.stp", top = kExternal + "sample_0.top";
  if (!std::filesystem::exists(stp)) GTEST_SKIP() << "no " << stp;
  const core::AfmFile f = edge::import_with_gwyddion(stp);
  ASSERT_FALSE(f.channels.empty());
  EXPECT_NEAR(f.channels[0].xreal_m, 2e-6, 1e-12);  // the header's 2 um, to float precision
  EXPECT_NEAR(f.channels[0].yreal_m, 2e-6, 1e-12);
  ASSERT_FALSE(f.warnings.empty());
  EXPECT_NE(f.warnings[0].find("Latin-1"), std::string::npos) << f.warnings[0];
  // A header in nm (sample_0.top: 500 nm) is read right and left alone.
  const core::AfmFile g = edge::import_with_gwyddion(top);
  EXPECT_NEAR(g.channels.at(0).xreal_m, 500e-9, 1e-15);
  EXPECT_TRUE(g.warnings.empty());
}
