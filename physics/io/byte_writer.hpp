// ByteWriter: little-endian output buffer for the binary writers, with
// size fields that are filled in when the object they measure is complete.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace telenano::io {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u32(std::uint32_t v);
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v);
  void f64(double v);
  void f64_array(std::span<const double> values);
  void f32_array(std::span<const double> values);  // saturating to ±FLT_MAX
  void raw(std::string_view s);
  void cstring(std::string_view s);  // s without NUL bytes, then one NUL

  // Reserve a u32 size field; returns its position.
  std::size_t begin_size();
  // Fill the size field at `pos` with the bytes written since it. False when
  // that exceeds 2^32 - 1.
  bool end_size(std::size_t pos);

  // A large float64 array by reference, not copied into the buffer: its
  // bytes count in the sizes and go out in place with write_file (a 4096²
  // map's 128 MB are not held twice). The values must outlive the writer.
  // bytes() is not available once one is added.
  void f64_array_ref(std::span<const double> values);

  // A float64 array of `count` values that do not exist yet: its bytes count
  // in the sizes, and write_file asks its `source` for them block by block
  // when it reaches the array (a .gsf converted to .gwy without the map:
  // docs/files.md, convert). bytes() is not available once one is added.
  void f64_array_streamed(std::size_t count);

  // Fills `block` with the next values of the streamed arrays, in order;
  // returns how many (fewer than block.size() only at an array's end or
  // when it has run dry). An exception leaves the file unwritten.
  using F64Source = std::function<std::size_t(std::span<double> block)>;

  void reserve(std::size_t n) { bytes_.reserve(n); }
  std::size_t size() const { return bytes_.size() + ref_bytes_; }
  std::vector<std::uint8_t>& bytes();
  // The buffer and the referenced and streamed arrays, in order, to `path`
  // (replacing it, whole or not at all); telenano::FileError on failure, and
  // when `source` gives fewer values than a streamed array announced.
  void write_file(const std::string& path, const F64Source& source = {}) const;

 private:
  struct Ref {
    std::size_t at;  // position in bytes_ where the array goes
    std::span<const double> values;  // empty for a streamed array
    std::size_t count;               // values in the array
    bool streamed;
  };
  std::vector<std::uint8_t> bytes_;
  std::vector<Ref> refs_;
  std::size_t ref_bytes_ = 0;
};

}  // namespace telenano::io
