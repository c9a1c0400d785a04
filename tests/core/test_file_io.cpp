// Safe file access (physics/core/file_read, file_write): special files are
// refused for what they are without blocking, inputs are capped, a file that
// changes under the read is refused (never a crash), writes are atomic (the
// old file survives any failure, concurrent writers never tear a file).
// Races run a bounded number of rounds (about a quarter of a second each).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "physics/core/error.hpp"
#include "tests/common/file_error_of.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/file_write.hpp"

using namespace telenano;
using test_util::file_error_of;
namespace fs = std::filesystem;

namespace {

class FileIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("telenano-file-io-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  static void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  static std::string get(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Files in the folder other than `keep` (a leftover temporary, say).
  std::vector<std::string> others(const std::string& keep) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != keep) out.push_back(e.path().filename().string());
    return out;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(FileIo, SpecialFilesAreRefusedForWhatTheyAre) {
  EXPECT_NE(file_error_of([&] { core::read_input_file(dir_.string(), 1 << 20); }).find("is a directory"), std::string::npos);
  EXPECT_NE(file_error_of([&] { core::read_input_file("/dev/zero", 1 << 20); }).find("is a character device"),
            std::string::npos);
  fs::create_symlink("/dev/zero", file("zero.gwy"));
  EXPECT_NE(file_error_of([&] { core::read_input_file(file("zero.gwy"), 1 << 20); }).find("character device"),
            std::string::npos);
  EXPECT_NE(file_error_of([&] { core::read_input_file(file("missing"), 1 << 20); }).find("no such file"), std::string::npos);
  // A FIFO without a writer: refused at once (a blocking open would hang here).
  ASSERT_EQ(::mkfifo(file("fifo").c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(file_error_of([&] { core::read_input_file(file("fifo"), 1 << 20); }).find("is a FIFO"), std::string::npos);
  EXPECT_NE(file_error_of([&] { core::read_file_head(file("fifo"), 8); }).find("is a FIFO"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST_F(FileIo, InputsAreCappedBeforeTheyAreRead) {
  put(file("a.json"), std::string(1000, ' '));
  EXPECT_EQ(core::read_input_text(file("a.json"), 1000, "parameter file").size(), 1000u);
  const std::string e = file_error_of([&] { core::read_input_text(file("a.json"), 999, "parameter file"); });
  EXPECT_NE(e.find("1000 bytes, more than the 999 bytes a parameter file can need"), std::string::npos) << e;
}

// A file truncated and rewritten in place (two versions of different sizes)
// while it is read: never a signal (the memory-mapped reader died of SIGBUS
// here), and every read that is accepted is a state the file had: one
// version's bytes only, whole, or cut where a write stood at that moment
// (the kernel grows a file a page at a time); a read whose size or time
// changed under it is refused.
TEST_F(FileIo, AReadBesideATruncatingWriterIsWholeOrRefused) {
  const std::string path = file("busy.bin");
  const std::string a(300000, 'a'), b(700000, 'b');
  put(path, a);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 0; !stop.load(); ++i) {
      const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC);
      const std::string& v = i % 2 ? a : b;
      ssize_t ignored = ::write(fd, v.data(), v.size());
      (void)ignored;
      ::close(fd);
    }
  });
  int whole = 0, refused = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
  while (std::chrono::steady_clock::now() < end) {
    try {
      const std::string got = core::read_input_text(path, 1 << 20, "file");
      const bool one_version = got.find_first_not_of(got.empty() ? 'a' : got[0]) == std::string::npos;
      ASSERT_TRUE(one_version) << "a read mixing two versions (" << got.size() << " bytes) was accepted";
      ASSERT_TRUE(got.size() == a.size() || got.size() == b.size() || got.size() % 4096 == 0) << got.size();
      ++whole;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("changed while it was read"), std::string::npos) << e.what();
      ++refused;
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(whole + refused, 10);
}

// The reader in pieces: the pieces are the file; a file cut after open is
// refused by the read that finds it short, one that grew by finish(), both
// as "changed while it was read"; the size cap holds at open.
TEST_F(FileIo, InputReaderReadsInPiecesAndRefusesAFileChangedMeanwhile) {
  const std::string path = file("pieces.bin");
  std::string text(100003, 'x');
  for (std::size_t k = 0; k < text.size(); ++k) text[k] = char('a' + k % 26);
  put(path, text);
  {
    core::InputReader in(path, 1 << 20, "file");
    ASSERT_EQ(in.size(), text.size());
    std::string got, piece(4096, '\0');
    while (in.offset() < in.size()) got.append(piece.data(), in.read(piece.data(), piece.size()));
    EXPECT_EQ(in.read(piece.data(), piece.size()), 0u);  // nothing past the size at open
    EXPECT_NO_THROW(in.finish());
    EXPECT_EQ(got, text);
  }
  {
    core::InputReader in(path, 1 << 20, "file");
    std::string piece(1000, '\0');
    in.read(piece.data(), piece.size());
    ::truncate(path.c_str(), 50000);
    std::string rest(text.size(), '\0');
    const std::string e = file_error_of([&] { in.read(rest.data(), rest.size()); });
    EXPECT_NE(e.find("changed while it was read"), std::string::npos) << e;
    EXPECT_NE(e.find("100003 bytes at the start, 50000 now"), std::string::npos) << e;
  }
  put(path, text);
  {
    core::InputReader in(path, 1 << 20, "file");
    std::string all(text.size(), '\0');
    in.read(all.data(), all.size());
    std::ofstream(path, std::ios::binary | std::ios::app) << "more";
    const std::string e = file_error_of([&] { in.finish(); });
    EXPECT_NE(e.find("changed while it was read"), std::string::npos) << e;
  }
  const std::string e = file_error_of([&] { core::InputReader in(path, 99999, "height-map file"); });
  EXPECT_NE(e.find("more than the 99999 bytes a height-map file can need"), std::string::npos) << e;
}

TEST_F(FileIo, AtomicWriteReplacesWholeAndLeavesNothingBehind) {
  const std::string path = file("out.txt");
  put(path, "old");
  ::chmod(path.c_str(), 0640);
  core::write_file_atomically(path, std::string_view("new contents"));
  EXPECT_EQ(get(path), "new contents");
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::all, fs::perms(0640));  // kept
  EXPECT_TRUE(others("out.txt").empty());
  // Through a symlink: the target is replaced, the link stays a link.
  fs::create_symlink(path, file("link.txt"));
  core::write_file_atomically(file("link.txt"), std::string_view("via link"));
  EXPECT_TRUE(fs::is_symlink(file("link.txt")));
  EXPECT_EQ(get(path), "via link");
}

TEST_F(FileIo, AFailedWriteLeavesTheOldFileUntouched) {
  const std::string path = file("keep.txt");
  put(path, "the old file");
  // Not committed (an exception on the way): nothing changes.
  {
    core::OutputFile out(path);
    out.write(std::string_view("half of a new one"));
  }
  EXPECT_EQ(get(path), "the old file");
  EXPECT_TRUE(others("keep.txt").empty());
  // A file-size limit (ulimit -f) in a child process: the write fails, the
  // old file is whole, the temporary file is gone.
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit small{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &small);
    try {
      core::write_file_atomically(path, std::string(100000, 'x'));
    } catch (const FileError& e) {
      ::_exit(std::string(e.what()).find("write failed") != std::string::npos ? 7 : 8);
    }
    ::_exit(9);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7) << "7: FileError 'write failed'; 8: another error; 9: no error";
  EXPECT_EQ(get(path), "the old file");
  EXPECT_TRUE(others("keep.txt").empty());
}

TEST_F(FileIo, DevicesAreWrittenDirectlyAndTheirErrorsSeen) {
  core::write_file_atomically("/dev/null", std::string_view("discarded"));
  const std::string e = file_error_of([] { core::write_file_atomically("/dev/full", std::string(10000, 'x')); });
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  EXPECT_NE(file_error_of([&] { core::OutputFile out(dir_.string()); }).find("is a directory"), std::string::npos);
  EXPECT_NE(file_error_of([&] { core::OutputFile out(file("no/such/folder/x.txt")); }).find("cannot create"),
            std::string::npos);
}

// Writers of different lengths on one path, and a reader beside them: every
// read and the final file are one writer's bytes, whole.
TEST_F(FileIo, ConcurrentWritersNeverTearAFile) {
  const std::string path = file("shared.bin");
  std::vector<std::string> versions;
  for (int w = 0; w < 4; ++w) versions.emplace_back(std::size_t(50000 + 30000 * w), char('A' + w));
  core::write_file_atomically(path, versions[0]);
  std::atomic<bool> stop{false};
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      while (!stop.load()) core::write_file_atomically(path, versions[std::size_t(w)]);
    });
  auto is_version = [&](const std::string& s) {
    for (const auto& v : versions)
      if (s == v) return true;
    return false;
  };
  int reads = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
  while (std::chrono::steady_clock::now() < end) {
    ASSERT_TRUE(is_version(core::read_input_text(path, 1 << 20, "file"))) << "a torn file";
    ++reads;
  }
  stop = true;
  for (auto& t : writers) t.join();
  EXPECT_TRUE(is_version(get(path)));
  EXPECT_TRUE(others("shared.bin").empty()) << "a temporary file was left";
  EXPECT_GT(reads, 10);
}
