// PNG encode/decode through libpng (Debian's libpng-dev), without OpenCV's
// codec stack (which loads GDAL, DICOM, HEIF ... into every command that
// touches a picture: issue 12, start-up). libpng's errors come back as
// telenano::FileError naming the file; it never prints.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace telenano::edge {

// A decoded raster: `channels` interleaved samples per pixel, each of
// `bits` (8 or 16) bits, row-major from the top row; 16-bit samples in host
// order.
struct Raster {
  int width = 0, height = 0, channels = 0, bits = 0;
  std::vector<std::uint16_t> samples;  // width·height·channels values
};

// What decode_png delivers, whatever the file holds (palette, grey, RGB,
// alpha, 1..16 bits).
enum class PngTarget {
  grey,  // one channel, 8 or 16 bits as in the file (colour: 0.299 R + 0.587 G + 0.114 B; alpha dropped)
  rgb8,  // three 8-bit channels (16-bit files: the high byte; alpha dropped)
};

// FileError(path, ...) when the bytes are not a PNG it can decode.
Raster decode_png(std::span<const std::uint8_t> bytes, const std::string& path, PngTarget target);

// Write an 8-bit grey (1), RGB (3) or 16-bit grey raster; `level` is zlib's
// 0..9. FileError when the file cannot be written.
void encode_png(const Raster& raster, const std::string& path, int level);

}  // namespace telenano::edge
