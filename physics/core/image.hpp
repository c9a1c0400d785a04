// An 8-bit image in memory, rows top-down (row 0 is the top of the picture),
// interleaved channels (RGBA after a read-back; RGB or BGR for video frames).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace telenano::core {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 4;
  std::vector<std::uint8_t> pixels;  // width*height*channels bytes

  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(std::size_t(w) * std::size_t(h) * std::size_t(c)) {}
  bool empty() const { return pixels.empty(); }
  std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels)]; }
  const std::uint8_t* at(int x, int y) const {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels)];
  }
};

// Channel order of a video frame handed to the OM panel.
enum class PixelOrder { rgb, bgr };

// Share of pixels whose largest channel difference exceeds `threshold`
// (0..255), over the first three channels; images must have equal shapes.
double fraction_differing(const Image& a, const Image& b, int threshold);

}  // namespace telenano::core
