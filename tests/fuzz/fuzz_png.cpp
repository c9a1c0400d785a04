// libFuzzer target: the PNG decoder (app/edge/png_codec) in both targets the
// app asks for, grey (height images) and RGB (pictures). It may reject its
// input only with FileError; what it accepts must have the size it claims
// and samples within its bit depth.
#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace {

void decode(std::span<const std::uint8_t> bytes, telenano::edge::PngTarget target) {
  using namespace telenano;
  edge::Raster r;
  try {
    r = edge::decode_png(bytes, "fuzz.png", target);
  } catch (const FileError&) {
    return;
  }
  const int want_channels = target == edge::PngTarget::grey ? 1 : 3;
  if (r.channels != want_channels) fuzz::finding("decoded PNG has the wrong channel count");
  if (r.bits != 8 && r.bits != 16) fuzz::finding("decoded PNG is not 8 or 16 bits");
  if (target == edge::PngTarget::rgb8 && r.bits != 8) fuzz::finding("an RGB picture decoded with 16 bits");
  if (r.samples.size() != std::size_t(r.width) * std::size_t(r.height) * std::size_t(r.channels))
    fuzz::finding("decoded PNG's samples do not match its size");
  for (const std::uint16_t v : r.samples)
    if (r.bits == 8 && v > 255) fuzz::finding("an 8-bit sample above 255");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  decode({data, size}, telenano::edge::PngTarget::grey);
  decode({data, size}, telenano::edge::PngTarget::rgb8);
  return 0;
}
