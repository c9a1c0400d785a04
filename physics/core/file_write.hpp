// Writing an output file so that it is either the old file or the whole new
// one, never a mix or a stub (docs/files.md, "Disks that fill, files that
// change"): the bytes go to a temporary file in the same folder
// (".NAME.XXXXXX.part"), which is flushed, fsync'ed when it replaces a
// file (a new file is not: nothing existed that a crash could lose) and
// then renamed over NAME. Any failure on the way (full disk, file-size limit, I/O error) is a
// telenano::FileError naming the file and the reason; the temporary file is
// removed and NAME is left as it was. Two processes writing one path each
// rename a complete file of their own: the last one wins, whole.
//
// The temporary file is also removed when telenano is stopped by SIGINT,
// SIGTERM, SIGHUP or SIGQUIT meanwhile (core::ScopedRemoval).
//
// An existing NAME that is a device or a FIFO (/dev/null, /dev/stdout, a
// pipe) is written directly, and every write and the close are checked.
// A symlink is followed: its target is replaced, the link stays.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include "physics/core/no_copy.hpp"

namespace telenano::core {

class ScopedRemoval;

class OutputFile : core::NoCopy {
 public:
  // Creates the temporary file (or opens the device). FileError when the
  // folder is missing or not writable, or NAME is a directory.
  explicit OutputFile(const std::string& path);
  // Without commit(): the temporary file is removed, NAME untouched.
  ~OutputFile();

  // A buffered stream into the file; a failed write is remembered and
  // reported by commit().
  std::ostream& stream();
  void write(std::string_view bytes);
  void write(std::span<const std::uint8_t> bytes) {
    write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }

  // Flush, fsync (when NAME exists), close, rename over NAME. FileError on
  // any failure.
  void commit();

  const std::string& path() const { return path_; }

 private:
  class Buffer;
  std::string path_;       // as given, for messages
  std::string target_;     // NAME with a symlink resolved
  std::string temp_;       // "" when writing a device directly
  int fd_ = -1;
  bool committed_ = false;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
  std::unique_ptr<ScopedRemoval> temp_guard_;
  [[noreturn]] void fail(const std::string& what, int err);
};

// The whole file at once through an OutputFile.
void write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes);
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace telenano::core
