#include "app/edge/png_file.hpp"

#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/io/file_bytes.hpp"

namespace telenano::edge {

// The picture is written as RGB (alpha dropped: views are opaque).
void write_png(const core::Image& image, const std::string& path) {
  if (image.channels != 3 && image.channels != 4) throw FileError(path, "only RGB or RGBA images are written");
  Raster r{image.width, image.height, 3, 8, {}};
  r.samples.resize(std::size_t(image.width) * std::size_t(image.height) * 3);
  std::size_t k = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      r.samples[k++] = p[0], r.samples[k++] = p[1], r.samples[k++] = p[2];
    }
  encode_png(r, path, 6);
}

core::Image read_png(const std::string& path) {
  const Raster r = decode_png(io::read_file_bytes(path, std::uint64_t(1) << 30), path, PngTarget::rgb8);
  core::Image out(r.width, r.height, 4);
  std::size_t k = 0;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      std::uint8_t* p = out.at(x, y);
      p[0] = std::uint8_t(r.samples[k++]), p[1] = std::uint8_t(r.samples[k++]), p[2] = std::uint8_t(r.samples[k++]);
      p[3] = 255;
    }
  return out;
}

}  // namespace telenano::edge
