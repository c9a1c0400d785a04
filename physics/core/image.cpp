#include "physics/core/image.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace telenano::core {

double fraction_differing(const Image& a, const Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.channels < 3)
    throw std::invalid_argument("fraction_differing: images differ in shape");
  std::size_t differing = 0;
  const std::size_t n = std::size_t(a.width) * std::size_t(a.height);
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = i * std::size_t(a.channels) + c;
      worst = std::max(worst, std::abs(int(a.pixels[k]) - int(b.pixels[k])));
    }
    if (worst > threshold) ++differing;
  }
  return n ? double(differing) / double(n) : 0.0;
}

}  // namespace telenano::core
