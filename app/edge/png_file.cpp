#include "app/edge/png_file.hpp"

#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/io/file_bytes.hpp"

namespace telenano::edge {

namespace {
// A picture telenano reads back (goldens, snapshots): 8192² RGBA compressed.
constexpr std::uint64_t kMaxPictureBytes = 256u << 20;
}  // namespace

void write_png(const core::Image& image, const std::string& path) {
  if (image.channels != 3 && image.channels != 4) throw FileError(path, "only RGB or RGBA images are written");
  // As before (OpenCV's RGBA -> BGR, then RGB in the file): an RGB PNG, the
  // alpha channel dropped, zlib level 6.
  const std::uint8_t* rgb = image.pixels.data();
  std::vector<std::uint8_t> packed;
  if (image.channels == 4) {
    packed.resize(std::size_t(image.width) * std::size_t(image.height) * 3);
    for (std::size_t k = 0, n = packed.size() / 3; k < n; ++k)
      for (int c = 0; c < 3; ++c) packed[3 * k + std::size_t(c)] = image.pixels[4 * k + std::size_t(c)];
    rgb = packed.data();
  }
  core::write_file_atomically(path, encode_png(rgb, image.width, image.height, 3, 8, 6, path));
}

core::Image read_png(const std::string& path) {
  return decode_png_rgba(io::read_file_bytes(path, kMaxPictureBytes), path);
}

}  // namespace telenano::edge
