#include "physics/io/file_bytes.hpp"

#include <cstdint>
#include <filesystem>

#include "physics/core/file_read.hpp"
#include "physics/core/file_write.hpp"

namespace telenano::io {

std::vector<std::uint8_t> read_file_bytes(const std::string& path, std::uint64_t max_bytes) {
  return core::read_input_file(path, max_bytes, "height-map file");
}

FileBytes::FileBytes(const std::string& path, std::uint64_t max_bytes) {
  buffer_ = core::read_input_buffer(path, max_bytes, "height-map file", &size_);
}

void reserve_samples(std::vector<double>& data, std::size_t count) {
  data.clear();
  data.reserve(count);
  core::advise_huge_pages(data.data(), count * sizeof(double));
}

void write_file_bytes(const std::string& path, std::span<const std::uint8_t> bytes) {
  core::write_file_atomically(path, bytes);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext)
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  return ext;
}

}  // namespace telenano::io
