// ByteCursor: bounded little-endian reads over a byte buffer for the binary
// readers. Every read checks the bytes left before it touches them and, when
// they are missing, throws telenano::FileError naming the file and the byte
// offset where the read started. Nothing here allocates from a size field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace telenano::io {

class ByteCursor {
 public:
  ByteCursor(std::span<const std::uint8_t> bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}

  std::size_t offset() const { return pos_; }
  std::size_t size() const { return bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool at_end() const { return pos_ == bytes_.size(); }
  const std::string& path() const { return path_; }
  const std::uint8_t* here() const { return bytes_.data() + pos_; }

  // Bytes from the current offset to `end` (an absolute offset <= size()).
  std::size_t left_before(std::size_t end) const { return end > pos_ ? end - pos_ : 0; }

  std::uint8_t u8(std::size_t end);
  std::uint32_t u32(std::size_t end);
  std::int32_t i32(std::size_t end);
  std::int64_t i64(std::size_t end);
  double f64(std::size_t end);
  // A NUL-terminated string that ends before `end`, at most max_len bytes.
  std::string_view cstring(std::size_t end, std::size_t max_len, std::string_view what);
  // Advance n bytes (checked against `end`).
  void skip(std::size_t n, std::size_t end, std::string_view what);
  void seek(std::size_t offset) { pos_ = offset; }

  // Throw a FileError at the current offset, or at a given one.
  [[noreturn]] void fail(const std::string& reason) const;
  [[noreturn]] void fail_at(std::size_t offset, const std::string& reason) const;

 private:
  void need(std::size_t n, std::size_t end, std::string_view what);
  std::span<const std::uint8_t> bytes_;
  std::string path_;
  std::size_t pos_ = 0;
};

// Little-endian decoding of raw memory (no bounds: callers check first).
std::uint32_t load_u32le(const std::uint8_t* p);
std::uint64_t load_u64le(const std::uint8_t* p);
double load_f64le(const std::uint8_t* p);
float load_f32le(const std::uint8_t* p);

}  // namespace telenano::io
