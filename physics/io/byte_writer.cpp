#include "physics/io/byte_writer.hpp"

#include <bit>
#include <cfloat>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>
#include <stdexcept>

#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"

namespace telenano::io {

void ByteWriter::u32(std::uint32_t v) {
  for (int k = 0; k < 4; ++k) bytes_.push_back(std::uint8_t(v >> (8 * k)));
}

void ByteWriter::f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }

void ByteWriter::f64(double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int k = 0; k < 8; ++k) bytes_.push_back(std::uint8_t(bits >> (8 * k)));
}

void ByteWriter::f64_array(std::span<const double> values) {
  const std::size_t at = bytes_.size();
  bytes_.resize(at + values.size() * 8);
  if constexpr (std::endian::native == std::endian::little) {
    if (!values.empty()) std::memcpy(bytes_.data() + at, values.data(), values.size() * 8);
  } else {
    for (std::size_t k = 0; k < values.size(); ++k) {
      const auto bits = std::bit_cast<std::uint64_t>(values[k]);
      for (int b = 0; b < 8; ++b) bytes_[at + 8 * k + std::size_t(b)] = std::uint8_t(bits >> (8 * b));
    }
  }
}

void ByteWriter::f32_array(std::span<const double> values) {
  bytes_.reserve(bytes_.size() + values.size() * 4);
  for (double v : values) {
    // A double beyond float's range would be undefined to convert: saturate.
    const double clamped = std::isfinite(v) ? std::fmax(-double(FLT_MAX), std::fmin(double(FLT_MAX), v)) : v;
    f32(static_cast<float>(clamped));
  }
}

void ByteWriter::raw(std::string_view s) {
  // resize + memcpy: GCC 12 misreports vector::insert after reserve (stringop-overflow).
  const std::size_t at = bytes_.size();
  bytes_.resize(at + s.size());
  if (!s.empty()) std::memcpy(bytes_.data() + at, s.data(), s.size());
}

void ByteWriter::cstring(std::string_view s) {
  for (char ch : s)
    if (ch != '\0') bytes_.push_back(static_cast<std::uint8_t>(ch));
  bytes_.push_back(0);
}

std::size_t ByteWriter::begin_size() {
  const std::size_t pos = bytes_.size();
  u32(0);
  return pos;
}

bool ByteWriter::end_size(std::size_t pos) {
  std::size_t size = bytes_.size() - pos - 4;
  for (const Ref& r : refs_)
    if (r.at > pos) size += r.count * 8;
  if (size > 0xFFFFFFFFu) return false;
  for (int k = 0; k < 4; ++k) bytes_[pos + std::size_t(k)] = std::uint8_t(size >> (8 * k));
  return true;
}

void ByteWriter::f64_array_ref(std::span<const double> values) {
  refs_.push_back({bytes_.size(), values, values.size(), false});
  ref_bytes_ += values.size() * 8;
}

void ByteWriter::f64_array_streamed(std::size_t count) {
  refs_.push_back({bytes_.size(), {}, count, true});
  ref_bytes_ += count * 8;
}

std::vector<std::uint8_t>& ByteWriter::bytes() {
  if (!refs_.empty()) throw std::logic_error("ByteWriter::bytes: arrays held by reference (use write_file)");
  return bytes_;
}

void ByteWriter::write_file(const std::string& path, const F64Source& source) const {
  // Through core::OutputFile: a temporary file renamed over PATH when whole,
  // so a failed write (disk full, a file-size limit) or a source that throws
  // (a .gsf that changed while read) keeps the old file and leaves no other.
  core::OutputFile file(path);
  const auto put = [&](const void* data, std::size_t n) {
    if (n > 0) file.write(std::string_view(static_cast<const char*>(data), n));
  };
  // Values in little-endian order: as they are, or a chunk at a time swapped.
  const auto put_values = [&](std::span<const double> values) {
    if constexpr (std::endian::native == std::endian::little) {
      put(values.data(), values.size() * 8);
    } else {
      constexpr std::size_t kChunk = 8192;  // values per conversion to little-endian
      for (std::size_t k = 0; k < values.size(); k += kChunk) {
        ByteWriter w;
        w.f64_array(values.subspan(k, std::min(kChunk, values.size() - k)));
        put(w.bytes_.data(), w.bytes_.size());
      }
    }
  };
  // One block for every streamed array, reused (32768 values, 256 KiB: the
  // pages are touched once, and each block is one write(2) past the buffer).
  std::vector<double> block;
  std::size_t done = 0;
  for (const Ref& r : refs_) {
    put(bytes_.data() + done, r.at - done);
    done = r.at;
    if (!r.streamed) {
      put_values(r.values);
      continue;
    }
    if (!source) throw std::logic_error("ByteWriter::write_file: a streamed array needs a source");
    block.resize(std::size_t(1) << 15);
    for (std::size_t left = r.count; left > 0;) {
      const std::size_t n = source(std::span(block).first(std::min(left, block.size())));
      if (n == 0) throw FileError(path, "internal: the samples ended " + std::to_string(left) + " values early");
      put_values(std::span<const double>(block).first(n));
      left -= n;
    }
  }
  put(bytes_.data() + done, bytes_.size() - done);
  file.commit();
}

}  // namespace telenano::io
