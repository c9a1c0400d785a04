// Files whose parts do not belong together (two writers at once, a damaged
// copy), files that change while they are read, and the file's own channel
// numbers kept from reading to writing.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include "physics/core/error.hpp"
#include "tests/common/file_error_of.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using telenano::test_util::make_map;

using test_util::file_error_of;

// The head of one writer's file and the tail of another's (what two
// non-atomic writers left behind): the lengths the formats fix disagree.
TEST(Integrity, GwyAndGsfRefuseBytesBeyondWhatTheirHeadersDeclare) {
  const core::HeightMap small = make_map(8, 6, 1), large = make_map(16, 12, 2);
  for (const bool gwy : {true, false}) {
    std::vector<std::uint8_t> a = gwy ? io::gwy_bytes(std::span(&small, 1)) : io::gsf_bytes(small);
    const std::vector<std::uint8_t> b = gwy ? io::gwy_bytes(std::span(&large, 1)) : io::gsf_bytes(large);
    a.insert(a.end(), b.begin() + long(a.size()), b.end());  // small's bytes, then the rest of large's
    const std::string e = file_error_of([&] {
      if (gwy)
        io::read_gwy_bytes(a, "mixed.gwy");
      else
        io::read_gsf_bytes(a, "mixed.gsf");
    });
    EXPECT_NE(e.find("do not belong together"), std::string::npos) << (gwy ? "gwy: " : "gsf: ") << e;
    // The file itself reads (the check is on the length, not a guess).
    const std::vector<std::uint8_t> whole = gwy ? io::gwy_bytes(std::span(&small, 1)) : io::gsf_bytes(small);
    EXPECT_NO_THROW(gwy ? (void)io::read_gwy_bytes(whole, "a.gwy") : (void)io::read_gsf_bytes(whole, "a.gsf"));
  }
}

// A .gwy truncated and rewritten in place while it is read (as by another
// program saving it): each read is one of the two maps or a FileError; the
// memory-mapped reader died of SIGBUS here.
TEST(Integrity, AGwyRewrittenWhileReadIsReadWholeOrRefused) {
  test_util::ScratchDir dir;
  const std::string path = dir.file("busy.gwy");
  const core::HeightMap a = make_map(256, 128, 1), b = make_map(128, 512, 2);
  const std::vector<std::uint8_t> va = io::gwy_bytes(std::span(&a, 1)), vb = io::gwy_bytes(std::span(&b, 1));
  test_util::write_bytes(path, va);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 0; !stop.load(); ++i) {
      const auto& v = i % 2 ? va : vb;
      const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC);
      for (std::size_t at = 0; at < v.size(); at += 8192) {  // in pieces, as a program saving it
        ssize_t ignored = ::write(fd, v.data() + at, std::min<std::size_t>(8192, v.size() - at));
        (void)ignored;
      }
      ::close(fd);
    }
  });
  int whole = 0, refused = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < end) {
    try {
      const core::AfmFile f = io::read_gwy(path);
      ASSERT_EQ(f.channels.size(), 1u);
      const core::HeightMap& m = f.channels[0];
      ASSERT_TRUE(m.data == a.data || m.data == b.data) << "a mixed map was accepted";
      ++whole;
    } catch (const FileError&) {
      ++refused;
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(whole + refused, 5);
}

TEST(Integrity, ChannelIdsOfAGwySurviveAConversionToGwy) {
  std::vector<core::HeightMap> maps = {make_map(4, 3, 1), make_map(4, 3, 2)};
  maps[0].channel_id = 3;
  maps[1].channel_id = 7;
  const core::AfmFile f = io::read_gwy_bytes(io::gwy_bytes(maps), "ids.gwy");
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels[0].channel_id, 3);
  EXPECT_EQ(f.channels[1].channel_id, 7);
  // Maps without numbers, or two with one number, are numbered 0, 1, ...
  maps[1].channel_id = 3;
  const core::AfmFile g = io::read_gwy_bytes(io::gwy_bytes(maps), "dup.gwy");
  EXPECT_EQ(g.channels[0].channel_id, 0);
  EXPECT_EQ(g.channels[1].channel_id, 1);
}

// A real file whose one channel is number 3 (TopoStats' file_landscape.gwy).
TEST(Integrity, RealGwyChannelNumbersAreRead) {
  const std::string path = test_util::samples_dir() + "/external/file_landscape.gwy";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const core::AfmFile f = io::read_gwy(path);
  ASSERT_EQ(f.channels.size(), 1u);
  EXPECT_EQ(f.channels[0].channel_id, 3);
}
