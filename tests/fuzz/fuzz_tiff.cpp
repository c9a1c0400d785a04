// libFuzzer target: the TIFF decoder (app/edge/tiff_codec) of height
// images. It may reject its input only with FileError; what it accepts must
// have the size it claims and grey levels within its bit depth.
#include <cmath>

#include "app/edge/tiff_codec.hpp"
#include "physics/core/error.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  edge::GreyTiff t;
  try {
    t = edge::decode_tiff({data, size}, "fuzz.tif");
  } catch (const FileError&) {
    return 0;
  }
  if (t.values.size() != std::size_t(t.width) * std::size_t(t.height))
    fuzz::finding("decoded TIFF's values do not match its size");
  if (t.bits != 8 && t.bits != 16 && t.bits != 32) fuzz::finding("decoded TIFF of an unexpected depth");
  const float full = t.bits == 8 ? 255.f : 65535.f;
  if (t.bits != 32)
    for (const float v : t.values)
      if (!(v >= 0.f && v <= full) || v != std::floor(v)) fuzz::finding("an integer grey level out of its range");
  return 0;
}
