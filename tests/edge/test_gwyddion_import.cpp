// Vendor formats through the Gwyddion program, and Gwyddion's view of the
// files telenano writes. Skipped (with a message) where Gwyddion or the shared
// samples are absent; the "not installed" and timeout paths run everywhere.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <fstream>

#include "app/edge/gwyddion_import.hpp"
#include "app/edge/height_file.hpp"
#include "app/edge/subprocess.hpp"
#include "physics/core/error.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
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

std::string error_of(const std::string& path, double timeout_s = 60) {
  try {
    edge::import_with_gwyddion(path, timeout_s);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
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
  ScopedEnv program("TELENANO_GWYDDION",
                    fake_program(dir,
                                 "case \"$1\" in --identify) echo \"$2: Fake (.mdt) [fakemod, 100]\";;\n"
                                 "--convert-to-gwy=*) printf 'GWYPjunk' > \"${1#--convert-to-gwy=}\";; esac"));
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
