// Whole-file reads and writes for the format readers and writers. Readers
// take the file as one buffer so that every declared size can be checked
// against the real length before anything is allocated from it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace telenano::io {

// Largest file a reader accepts (4 GiB: a .gwy cannot be larger, and 2^28
// double samples take 2 GiB).
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t(1) << 32;

// The file's bytes; telenano::FileError when it cannot be opened or read, is
// a directory, or is larger than max_bytes.
std::vector<std::uint8_t> read_file_bytes(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);

// A file's bytes for reading: memory-mapped when it is a regular file (no
// copy, so a 134 MB .gwy costs no second buffer), read into memory otherwise.
// Same errors and size limit as read_file_bytes. (A mapped file that another
// program truncates while we read it would fault; reading from a stable file,
// whatever its content, cannot.)
class FileBytes {
 public:
  explicit FileBytes(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  void* mapping_ = nullptr;  // munmap on destruction when set
  std::vector<std::uint8_t> buffer_;
};

// Room for `count` samples in `data` (emptied), backed by transparent huge
// pages where the kernel offers them on request (THP "madvise"): a 4096²
// map's 128 MB then take 64 page faults instead of 32768, and the samples
// are appended without the zero-fill a resize does first.
void reserve_samples(std::vector<double>& data, std::size_t count);

// Write `bytes` to `path` (replacing it); telenano::FileError on failure.
void write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes);

// Lower-case extension with its dot (".gwy", ".tiff"); "" when there is none.
std::string lower_extension(const std::string& path);

}  // namespace telenano::io
