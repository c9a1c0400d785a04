// A grey raster as the image codecs (png_codec, tiff_codec) hand it to the
// height-map side: 8- or 16-bit levels, or 32-bit float values, row 0 on
// top. What the levels mean physically is the sidecar's business
// (app/edge/image_io.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace telenano::edge {

struct GreyRaster {
  int width = 0;
  int height = 0;
  int bits = 8;                        // 8 or 16: `levels`; 32: float `values`
  std::vector<std::uint16_t> levels;   // width*height grey levels
  std::vector<float> values;           // width*height values (32-bit float TIFF)

  std::size_t area() const { return std::size_t(width) * std::size_t(height); }
  // Full-scale grey level (255, 65535); 0 for float values.
  double full_scale() const { return bits == 8 ? 255.0 : bits == 16 ? 65535.0 : 0.0; }
};

// Grey from colour the way OpenCV's cvtColor (and so telenano before its own
// codecs) computes it: Y = (4899 R + 9617 G + 1868 B + 8192) >> 14, the
// ITU-R 601 weights in 14-bit fixed point; exact for grey pixels (R=G=B).
inline std::uint16_t grey_of_rgb(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
  return std::uint16_t((4899u * r + 9617u * g + 1868u * b + 8192u) >> 14);
}

}  // namespace telenano::edge
