// PNG in memory on libpng (no OpenCV codec stack: issue 12), with the
// transforms and encoder settings OpenCV's imgcodecs used, so that the
// pixels telenano reads and the bytes it writes stay what they were:
//   - decode_png_grey: any PNG as grey of its own depth (16-bit stays 16,
//     palette and 1/2/4-bit grey become 8-bit, colour goes through libpng's
//     rgb_to_gray with weights 0.299/0.587, alpha is dropped);
//   - decode_png_rgba: any PNG as 8-bit RGBA (16 bits stripped to 8, grey to
//     RGB, palette expanded, the alpha of the file dropped and set to 255);
//   - encode_png: level < 0 is imwrite's default (SUB filter, zlib level 1,
//     Z_RLE), 0..9 a zlib level with libpng's adaptive filters.
// Hostile input: libpng's own checks (CRCs, chunk lengths), at most 2^28
// pixels, and no more decoded bytes than deflate can make of the file
// (1032:1), so a small file cannot claim gigabytes. libpng's warnings never
// reach stderr; its error is the message of the FileError.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "app/edge/raster.hpp"
#include "physics/core/image.hpp"

namespace telenano::edge {

// `name` labels the FileError (what, at which byte when libpng says).
GreyRaster decode_png_grey(std::span<const std::uint8_t> bytes, const std::string& name);
core::Image decode_png_rgba(std::span<const std::uint8_t> bytes, const std::string& name);

// True when the bytes start with the PNG signature.
bool is_png(std::span<const std::uint8_t> bytes);

// `pixels`: height rows of width*channels samples, 8-bit bytes or (bit_depth
// 16) native-endian uint16. channels 1 (grey), 3 (RGB) or 4 (RGBA).
std::vector<std::uint8_t> encode_png(const void* pixels, int width, int height, int channels, int bit_depth,
                                     int level, const std::string& name);

}  // namespace telenano::edge
