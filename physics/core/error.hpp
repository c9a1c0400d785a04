// Error types shared by every module. Each carries one line of text that the
// command line prints as is: what went wrong, where, and why.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace telenano {

// Bad user input that is not a file: a command-line value, a parameter.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that cannot be read: names the file, the byte offset and the reason.
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& path, std::size_t byte_offset, const std::string& reason)
      : std::runtime_error(path + ": at byte " + std::to_string(byte_offset) + ": " + reason),
        path_(path),
        byte_offset_(byte_offset) {}
  // For failures that have no meaningful offset (cannot open, cannot write).
  FileError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": " + reason), path_(path), byte_offset_(0) {}

  const std::string& path() const { return path_; }
  std::size_t byte_offset() const { return byte_offset_; }

 private:
  std::string path_;
  std::size_t byte_offset_;
};

}  // namespace telenano
