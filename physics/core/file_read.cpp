#include "physics/core/file_read.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::core {

namespace {

const char* kind_of_mode(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (!S_ISREG(mode)) return "a special file";
  return "";
}

bool same_state(const struct stat& a, const struct stat& b) {
  return a.st_size == b.st_size && a.st_mtim.tv_sec == b.st_mtim.tv_sec && a.st_mtim.tv_nsec == b.st_mtim.tv_nsec &&
         a.st_ino == b.st_ino && a.st_dev == b.st_dev;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Open for reading, refusing what is not a regular file; the file's state in *st.
void open_regular(const std::string& path, Fd& f, struct stat* st) {
  if (path.empty()) throw FileError("''", "no file name given");
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait for one.
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (f.fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw FileError(path, "cannot open: no such file");
    throw FileError(path, std::string("cannot open: ") + std::strerror(err));
  }
  if (::fstat(f.fd, st) != 0) throw FileError(path, std::string("cannot stat: ") + std::strerror(errno));
  if (const char* kind = kind_of_mode(st->st_mode); *kind)
    throw FileError(path, std::string("is ") + kind + ", not a regular file");
  // Back to blocking reads (O_NONBLOCK has no effect on regular files, but be plain).
  ::fcntl(f.fd, F_SETFL, ::fcntl(f.fd, F_GETFL) & ~O_NONBLOCK);
}

// The whole file into the buffer that allocate(size) returns (one copy).
template <class Allocate>
void read_whole(const std::string& path, std::uint64_t max_bytes, const char* what, Allocate allocate) {
  Fd f;
  struct stat before {};
  open_regular(path, f, &before);
  const std::uint64_t size = std::uint64_t(before.st_size);
  if (size > max_bytes)
    throw FileError(path, "is " + std::to_string(size) + " bytes, more than the " + byte_size_text(max_bytes) +
                              " a " + what + " can need");

  char* const data = allocate(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(f.fd, data + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path, got, std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  // A file that grew past its size at open: one more byte tells.
  std::uint8_t extra = 0;
  ssize_t more = 0;
  do {
    more = got == size ? ::read(f.fd, &extra, 1) : 0;
  } while (more < 0 && errno == EINTR);
  struct stat after {};
  const bool stat_ok = ::fstat(f.fd, &after) == 0;
  if (got != size || more > 0 || !stat_ok || !same_state(before, after))
    throw FileError(path, "changed while it was read (another program is writing it: " + std::to_string(size) +
                              " bytes at the start, " + std::to_string(stat_ok ? after.st_size : 0) +
                              " now); try again when it is complete");
}

}  // namespace

void advise_huge_pages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

std::string special_file_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  return kind_of_mode(st.st_mode);
}

std::string byte_size_text(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t(1) << 30) && bytes % (std::uint64_t(1) << 30) == 0)
    return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (std::uint64_t(1) << 20) && bytes % (std::uint64_t(1) << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::vector<std::uint8_t> read_input_file(const std::string& path, std::uint64_t max_bytes, const char* what) {
  std::vector<std::uint8_t> bytes;
  read_whole(path, max_bytes, what, [&](std::size_t n) {
    bytes.reserve(n);
    advise_huge_pages(bytes.data(), n);  // before resize() first touches it
    bytes.resize(n);
    return reinterpret_cast<char*>(bytes.data());
  });
  return bytes;
}

std::unique_ptr<std::uint8_t[]> read_input_buffer(const std::string& path, std::uint64_t max_bytes, const char* what,
                                                  std::size_t* size) {
  std::unique_ptr<std::uint8_t[]> buffer;
  read_whole(path, max_bytes, what, [&](std::size_t n) {
    buffer = std::make_unique_for_overwrite<std::uint8_t[]>(n ? n : 1);
    advise_huge_pages(buffer.get(), n);  // before read(2) first touches it
    *size = n;
    return reinterpret_cast<char*>(buffer.get());
  });
  return buffer;
}

std::vector<std::uint8_t> read_file_head(const std::string& path, std::size_t count) {
  Fd f;
  struct stat st {};
  open_regular(path, f, &st);
  std::vector<std::uint8_t> head(count);
  std::size_t got = 0;
  while (got < count) {
    const ssize_t n = ::read(f.fd, head.data() + got, count - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path, got, std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;
    got += std::size_t(n);
  }
  head.resize(got);
  return head;
}

std::string read_input_text(const std::string& path, std::uint64_t max_bytes, const char* what) {
  std::string text;
  read_whole(path, max_bytes, what, [&](std::size_t n) {
    text.reserve(n);
    advise_huge_pages(text.data(), n);
    text.resize(n);
    return text.data();
  });
  return text;
}

}  // namespace telenano::core
