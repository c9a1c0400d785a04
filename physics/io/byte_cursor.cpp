#include "physics/io/byte_cursor.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::io {

std::uint32_t load_u32le(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

std::uint64_t load_u64le(const std::uint8_t* p) {
  return std::uint64_t(load_u32le(p)) | std::uint64_t(load_u32le(p + 4)) << 32;
}

double load_f64le(const std::uint8_t* p) { return std::bit_cast<double>(load_u64le(p)); }

float load_f32le(const std::uint8_t* p) { return std::bit_cast<float>(load_u32le(p)); }

void ByteCursor::fail(const std::string& reason) const { throw FileError(path_, pos_, reason); }

void ByteCursor::fail_at(std::size_t offset, const std::string& reason) const {
  throw FileError(path_, offset, reason);
}

void ByteCursor::need(std::size_t n, std::size_t end, std::string_view what) {
  if (end > bytes_.size()) end = bytes_.size();
  if (pos_ > end || end - pos_ < n) {
    const bool file_ends = end == bytes_.size();
    fail(std::string(file_ends ? "file ends inside " : "object ends inside ") + std::string(what) + " (need " +
         std::to_string(n) + " bytes, " + std::to_string(left_before(end)) + " left)");
  }
}

std::uint8_t ByteCursor::u8(std::size_t end) {
  need(1, end, "a 1-byte value");
  return bytes_[pos_++];
}

std::uint32_t ByteCursor::u32(std::size_t end) {
  need(4, end, "a 4-byte integer");
  const std::uint32_t v = load_u32le(here());
  pos_ += 4;
  return v;
}

std::int32_t ByteCursor::i32(std::size_t end) { return std::bit_cast<std::int32_t>(u32(end)); }

std::int64_t ByteCursor::i64(std::size_t end) {
  need(8, end, "an 8-byte integer");
  const std::uint64_t v = load_u64le(here());
  pos_ += 8;
  return std::bit_cast<std::int64_t>(v);
}

double ByteCursor::f64(std::size_t end) {
  need(8, end, "an 8-byte double");
  const double v = load_f64le(here());
  pos_ += 8;
  return v;
}

std::string_view ByteCursor::cstring(std::size_t end, std::size_t max_len, std::string_view what) {
  if (end > bytes_.size()) end = bytes_.size();
  const std::size_t start = pos_;
  const std::size_t limit = std::min(end, start + max_len + 1);
  const void* nul = start < limit ? std::memchr(bytes_.data() + start, 0, limit - start) : nullptr;
  if (!nul) {
    if (limit == start + max_len + 1)
      fail(std::string(what) + " is longer than " + std::to_string(max_len) + " bytes (or lacks its NUL)");
    fail(std::string(end == bytes_.size() ? "file" : "object") + " ends inside " + std::string(what) +
         " (no terminating NUL)");
  }
  const std::size_t len = std::size_t(static_cast<const std::uint8_t*>(nul) - (bytes_.data() + start));
  pos_ = start + len + 1;
  return {reinterpret_cast<const char*>(bytes_.data() + start), len};
}

void ByteCursor::skip(std::size_t n, std::size_t end, std::string_view what) {
  need(n, end, what);
  pos_ += n;
}

}  // namespace telenano::io
