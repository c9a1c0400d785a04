// libFuzzer target: the TIFF decoder (app/edge/tiff_codec) behind 8/16-bit
// and float height-map images. It may refuse only with telenano::FileError;
// a 16-bit image it accepts must encode (telenano's LZW layout) and decode
// to the same levels.
#include "app/edge/tiff_codec.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace telenano;
  const auto read = fuzz::accepted([&] { return edge::decode_tiff_grey({data, size}, "fuzz.tif"); });
  if (!read) return 0;
  const edge::GreyRaster& grey = *read;
  const std::size_t n = grey.bits == 32 ? grey.values.size() : grey.levels.size();
  if (n != grey.area()) fuzz::finding("raster size does not match its shape");
  if (grey.bits == 16) {
    const auto encoded = edge::encode_tiff_grey16(grey.levels.data(), grey.width, grey.height, "fuzz-rewritten.tif");
    const edge::GreyRaster again = edge::decode_tiff_grey(encoded, "fuzz-rewritten.tif");
    if (again.levels != grey.levels || again.bits != 16) fuzz::finding("16-bit TIFF round trip changed the levels");
  }
  return 0;
}
