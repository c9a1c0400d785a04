// The --targets reader at its edges (issue 13): a folder, a FIFO (at once:
// a blocking open would hang here), a device and a symlink to one are
// refused for what they are, and a file larger than a target list can need
// is refused before it is read.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "app/tasks/assembly_session.hpp"
#include "tests/common/file_error_of.hpp"

using namespace telenano;
using test_util::file_error_of;
namespace fs = std::filesystem;

TEST(TargetsFile, SpecialFilesAreRefusedForWhatTheyAre) {
  const fs::path dir = fs::temp_directory_path() / ("telenano-targets-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "folder.json");
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir / "zero.json");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(file_error_of([&] { tasks::read_targets((dir / "folder.json").string()); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(file_error_of([&] { tasks::read_targets((dir / "fifo.json").string()); }).find("is a FIFO"),
            std::string::npos);
  EXPECT_NE(file_error_of([&] { tasks::read_targets("/dev/zero"); }).find("character device"), std::string::npos);
  EXPECT_NE(file_error_of([&] { tasks::read_targets((dir / "zero.json").string()); }).find("character device"),
            std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "the reader waited on a FIFO";
  // 2 MB of spaces: more than the megabyte a target list may take.
  std::ofstream(dir / "big.json") << std::string(2u << 20, ' ');
  EXPECT_NE(file_error_of([&] { tasks::read_targets((dir / "big.json").string()); }).find("targets file can need"),
            std::string::npos);
  fs::remove_all(dir);
}
