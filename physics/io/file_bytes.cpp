#include "physics/io/file_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "physics/core/error.hpp"

namespace telenano::io {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace

std::vector<std::uint8_t> read_file_bytes(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw FileError(path, "cannot open: " + std::string(ec ? ec.message() : "no such file"));
  if (std::filesystem::is_directory(status)) throw FileError(path, "is a directory, not a file");
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw FileError(path, std::string("cannot open: ") + std::strerror(errno));
  // Regular files: take the size first; other files (pipes) are read in chunks.
  std::vector<std::uint8_t> bytes;
  if (std::filesystem::is_regular_file(status)) {
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw FileError(path, "cannot get its size: " + ec.message());
    if (size > max_bytes)
      throw FileError(path, "file of " + std::to_string(size) + " bytes is larger than the " +
                                std::to_string(max_bytes) + "-byte limit");
    bytes.resize(std::size_t(size));
    const std::size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), file.get());
    if (got != bytes.size()) throw FileError(path, got, "read failed (file shrank while reading?)");
    return bytes;
  }
  std::uint8_t chunk[1 << 16];
  for (;;) {
    const std::size_t got = std::fread(chunk, 1, sizeof chunk, file.get());
    if (got == 0) break;
    if (bytes.size() + got > max_bytes) throw FileError(path, bytes.size(), "input larger than the size limit");
    bytes.insert(bytes.end(), chunk, chunk + got);
  }
  if (std::ferror(file.get())) throw FileError(path, bytes.size(), "read failed");
  return bytes;
}

FileBytes::FileBytes(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  const bool regular = !ec && std::filesystem::is_regular_file(status);
  const int fd = regular ? ::open(path.c_str(), O_RDONLY | O_CLOEXEC) : -1;
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) {
    if (fd >= 0) ::close(fd);
    buffer_ = read_file_bytes(path, max_bytes);  // errors, empty and special files
    data_ = buffer_.data();
    size_ = buffer_.size();
    return;
  }
  if (std::uint64_t(st.st_size) > max_bytes) {
    ::close(fd);
    throw FileError(path, "file of " + std::to_string(st.st_size) + " bytes is larger than the " +
                              std::to_string(max_bytes) + "-byte limit");
  }
  // MAP_POPULATE: every reader reads the whole file, so its pages are mapped
  // in one call rather than by a page fault each (16384 for a 64 MB .gsf).
  void* map = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) {
    buffer_ = read_file_bytes(path, max_bytes);
    data_ = buffer_.data();
    size_ = buffer_.size();
    return;
  }
  ::madvise(map, std::size_t(st.st_size), MADV_SEQUENTIAL);
  mapping_ = map;
  data_ = static_cast<const std::uint8_t*>(map);
  size_ = std::size_t(st.st_size);
}

FileBytes::~FileBytes() {
  if (mapping_) ::munmap(mapping_, size_);
}

void reserve_samples(std::vector<double>& data, std::size_t count) {
  data.clear();
  data.reserve(count);
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data.data()) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data.data() + count)) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}

void write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw FileError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
    throw FileError(path, std::string("write failed: ") + std::strerror(errno));
  if (std::fclose(file.release()) != 0) throw FileError(path, std::string("write failed: ") + std::strerror(errno));
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext)
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  return ext;
}

}  // namespace telenano::io
