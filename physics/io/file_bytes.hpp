// Whole-file reads and writes for the format readers and writers. Readers
// take the file as one buffer so that every declared size can be checked
// against the real length before anything is allocated from it. Both sides
// are core's safe file access (physics/core/file_read.hpp, file_write.hpp):
// regular files only, read(2) not a map (no SIGBUS when a file shrinks),
// a file changing under the read refused, writes atomic (temporary + rename).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "physics/core/file_read.hpp"

namespace telenano::io {

// Largest file a reader accepts (4 GiB: a .gwy cannot be larger, and 2^28
// double samples take 2 GiB).
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t(1) << 32;

// The file's bytes; telenano::FileError when it cannot be opened or read, is
// not a regular file, is larger than max_bytes, or changes while it is read.
std::vector<std::uint8_t> read_file_bytes(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);

// A file's bytes for reading, in one buffer that is filled once (not zeroed
// first). Same errors and size limit as read_file_bytes.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);
  std::span<const std::uint8_t> bytes() const { return {buffer_.get(), size_}; }

 private:
  std::unique_ptr<std::uint8_t[]> buffer_;
  std::size_t size_ = 0;
};

// The same file opened to be read in pieces (core::InputReader): same
// errors and size limit; call finish() after the last read.
class FileReader : public core::InputReader {
 public:
  explicit FileReader(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);
};

// Room for `count` samples in `data` (emptied), backed by transparent huge
// pages where the kernel offers them on request (THP "madvise"): a 4096²
// map's 128 MB then take 64 page faults instead of 32768, and the samples
// are appended without the zero-fill a resize does first.
void reserve_samples(std::vector<double>& data, std::size_t count);

// Write `bytes` to `path` atomically (core::write_file_atomically): the old
// file stays whole when anything fails; telenano::FileError then.
void write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes);

// Lower-case extension with its dot (".gwy", ".tiff"); "" when there is none.
std::string lower_extension(const std::string& path);

}  // namespace telenano::io
