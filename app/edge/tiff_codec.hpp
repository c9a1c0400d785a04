// TIFF in memory on libtiff (no OpenCV codec stack: issue 12):
//   - decode_tiff_grey: the first image of a TIFF as grey, as telenano read
//     it through OpenCV before: 16-bit grey kept, 32-bit float grey as
//     values, 8-bit anything (grey, palette, RGB, ...) through libtiff's RGBA
//     reader, 16-bit RGB(A) reduced to grey with OpenCV's weights;
//   - encode_tiff_grey16: the layout OpenCV's TiffEncoder wrote (LZW,
//     horizontal predictor, 8 KiB strips, SampleFormat uint), byte for byte.
// Hostile input: at most 2^28 pixels and a cap on any one allocation inside
// libtiff; its warnings and errors go to the FileError, never to stderr.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "app/edge/raster.hpp"

namespace telenano::edge {

GreyRaster decode_tiff_grey(std::span<const std::uint8_t> bytes, const std::string& name);

// True when the bytes start with a TIFF byte-order mark and 42 (or BigTIFF's 43).
bool is_tiff(std::span<const std::uint8_t> bytes);

// width*height native uint16 levels, row 0 on top.
std::vector<std::uint8_t> encode_tiff_grey16(const std::uint16_t* levels, int width, int height,
                                             const std::string& name);

}  // namespace telenano::edge
