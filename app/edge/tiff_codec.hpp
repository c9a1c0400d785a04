// Grey TIFF height maps through libtiff (Debian's libtiff-dev), without
// OpenCV's codec stack (issue 12, start-up). Reads strip-organised, one or
// more samples per pixel (colour becomes grey: 0.299 R + 0.587 G + 0.114 B),
// 8/16-bit unsigned or 32-bit float; writes 16-bit grey, LZW-compressed.
// libtiff's messages are silenced; failures are telenano::FileError.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace telenano::edge {

struct GreyTiff {
  int width = 0, height = 0;
  int bits = 0;          // 8, 16 (unsigned) or 32 (float)
  std::vector<float> values;  // row-major from the top row: the grey level (or z of a float TIFF)
};

GreyTiff decode_tiff(std::span<const std::uint8_t> bytes, const std::string& path);
void encode_tiff_grey16(const std::vector<std::uint16_t>& grey, int width, int height, const std::string& path);

}  // namespace telenano::edge
