// libFuzzer target: the PNG decoders (app/edge/png_codec) behind 16-bit
// height-map images and the pictures telenano reads back. Each may refuse
// only with telenano::FileError; what the grey decoder accepts must encode
// and decode to the same levels, and the RGBA decoder's picture must have
// the shape the grey one found.
#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  const std::span<const std::uint8_t> bytes(data, size);
  const auto read = fuzz::accepted([&] { return edge::decode_png_grey(bytes, "fuzz.png"); });
  if (!read) return 0;
  const edge::GreyRaster& grey = *read;
  if (grey.levels.size() != grey.area() || (grey.bits != 8 && grey.bits != 16)) fuzz::finding("grey raster malformed");
  // Round trip through the encoder at the decoded depth.
  std::vector<std::uint8_t> packed;
  const void* pixels = grey.levels.data();
  if (grey.bits == 8) {
    packed.assign(grey.levels.begin(), grey.levels.end());
    pixels = packed.data();
  }
  const auto encoded = edge::encode_png(pixels, grey.width, grey.height, 1, grey.bits, -1, "fuzz-rewritten.png");
  const edge::GreyRaster again = edge::decode_png_grey(encoded, "fuzz-rewritten.png");
  if (again.levels != grey.levels || again.bits != grey.bits) fuzz::finding("grey PNG round trip changed the levels");
  try {
    const core::Image rgba = edge::decode_png_rgba(bytes, "fuzz.png");
    if (rgba.width != grey.width || rgba.height != grey.height || rgba.pixels.size() != grey.area() * 4)
      fuzz::finding("the RGBA decode disagrees with the grey one about the shape");
  } catch (const FileError&) {
    // The two transform chains may meet a damaged row at different places.
  }
  return 0;
}
