// libpng reports errors by longjmp: every libpng call sits in a small
// function that holds no C++ object across its setjmp (read_header,
// read_rows, write_all), and the C++ side allocates between them.
#include "app/edge/png_codec.hpp"

#include <png.h>
#include <zlib.h>

#include <bit>
#include <cstdio>
#include <cstring>

#include "physics/core/error.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::edge {

namespace {

// Deflate cannot expand a byte into more than ~1032 (RFC 1951's best case:
// 258-byte matches in 2-bit codes); a claim beyond that is not a real PNG.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

struct PngIo {
  std::span<const std::uint8_t> in;
  std::size_t pos = 0;
  std::vector<std::uint8_t>* out = nullptr;
  bool out_of_memory = false;
  char error[200] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* io = static_cast<PngIo*>(png_get_error_ptr(png));
  std::snprintf(io->error, sizeof io->error, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

// libpng's warnings (a bad CRC in an ancillary chunk, an unknown profile)
// do not stop the read and would break the one-line contract on stderr.
void on_warning(png_structp, png_const_charp) {}

void read_bytes(png_structp png, png_bytep data, png_size_t count) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (count > io->in.size() - io->pos) png_error(png, "the file ends inside the image");
  std::memcpy(data, io->in.data() + io->pos, count);
  io->pos += count;
}

void write_bytes(png_structp png, png_bytep data, png_size_t count) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  try {
    io->out->insert(io->out->end(), data, data + count);
  } catch (...) {
    io->out_of_memory = true;
  }
  if (io->out_of_memory) png_error(png, "out of memory");
}

void flush_nothing(png_structp) {}

struct Header {
  png_uint_32 width = 0, height = 0;
  int out_channels = 0, out_depth = 0;
  std::uint64_t in_raw_bytes = 0;  // the decompressed data the file claims
  std::size_t out_rowbytes = 0;
};

// png_read_info, then the transforms OpenCV's PngDecoder::readData asks for
// (IMREAD_GRAYSCALE|IMREAD_ANYDEPTH for grey, IMREAD_COLOR for rgb).
bool read_header(png_structp png, png_infop info, bool rgb, Header* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 1u << 20, 1u << 20);
  png_read_info(png, info);
  h->width = png_get_image_width(png, info);
  h->height = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  h->in_raw_bytes = std::uint64_t(png_get_rowbytes(png, info) + 1) * h->height;
  if (depth == 16) {
    if (rgb)
      png_set_strip_16(png);
    else if constexpr (std::endian::native == std::endian::little)
      png_set_swap(png);
  }
  png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (rgb) {
    if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  } else {
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  h->out_channels = png_get_channels(png, info);
  h->out_depth = png_get_bit_depth(png, info);
  h->out_rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct Decoded {
  Header h;
  std::vector<std::uint8_t> pixels;  // height * out_rowbytes
};

Decoded decode(std::span<const std::uint8_t> bytes, bool rgb, const std::string& name) {
  if (!is_png(bytes)) throw FileError(name, 0, "not a PNG file (no PNG signature)");
  PngIo io;
  io.in = bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw FileError(name, "cannot decode the PNG: out of memory");
  }
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};
  png_set_read_fn(png, &io, read_bytes);
  Decoded d;
  auto failed = [&] { return FileError(name, io.pos, std::string("cannot decode the PNG: ") + io.error); };
  if (!read_header(png, info, rgb, &d.h)) throw failed();
  const std::uint64_t area = std::uint64_t(d.h.width) * d.h.height;
  if (area > core::kMaxSamples)
    throw FileError(name, 16, "PNG of " + std::to_string(d.h.width) + "x" + std::to_string(d.h.height) +
                                  " pixels exceeds the limit of 2^28");
  if (d.h.in_raw_bytes > kMaxDeflateRatio * bytes.size())
    throw FileError(name, 16, "PNG of " + std::to_string(d.h.width) + "x" + std::to_string(d.h.height) +
                                  " pixels cannot be held in " + std::to_string(bytes.size()) + " bytes (damaged header)");
  const bool depth_ok = rgb ? d.h.out_depth == 8 : (d.h.out_depth == 8 || d.h.out_depth == 16);
  if (d.h.out_channels != (rgb ? 3 : 1) || !depth_ok)
    throw FileError(name, 16, "PNG colour type is not one telenano decodes");
  d.pixels.resize(std::size_t(d.h.height) * d.h.out_rowbytes);
  std::vector<png_bytep> rows(d.h.height);
  for (png_uint_32 y = 0; y < d.h.height; ++y) rows[y] = d.pixels.data() + std::size_t(y) * d.h.out_rowbytes;
  if (!read_rows(png, info, rows.data())) throw failed();
  return d;
}

struct EncodeJob {
  const void* pixels;
  int width, height, channels, depth, level;
};

// The calls and their order are OpenCV's PngEncoder::write, whose bytes
// telenano's PNGs had (same libpng and zlib: same bytes).
bool write_all(png_structp png, png_infop info, const EncodeJob& job, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  if (job.level >= 0) {
    png_set_compression_level(png, job.level);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
  }
  png_set_compression_strategy(png, job.level >= 0 ? Z_DEFAULT_STRATEGY : Z_RLE);
  const int color_type = job.channels == 1   ? PNG_COLOR_TYPE_GRAY
                         : job.channels == 3 ? PNG_COLOR_TYPE_RGB
                                             : PNG_COLOR_TYPE_RGBA;
  png_set_IHDR(png, info, png_uint_32(job.width), png_uint_32(job.height), job.depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (job.depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

bool is_png(std::span<const std::uint8_t> bytes) { return bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0; }

GreyRaster decode_png_grey(std::span<const std::uint8_t> bytes, const std::string& name) {
  Decoded d = decode(bytes, false, name);
  GreyRaster r;
  r.width = int(d.h.width);
  r.height = int(d.h.height);
  r.bits = d.h.out_depth;
  r.levels.resize(r.area());
  for (std::size_t y = 0; y < std::size_t(r.height); ++y) {
    const std::uint8_t* row = d.pixels.data() + y * d.h.out_rowbytes;
    std::uint16_t* out = r.levels.data() + y * std::size_t(r.width);
    if (r.bits == 16)
      std::memcpy(out, row, std::size_t(r.width) * 2);  // native order (png_set_swap)
    else
      for (int x = 0; x < r.width; ++x) out[x] = row[x];
  }
  return r;
}

core::Image decode_png_rgba(std::span<const std::uint8_t> bytes, const std::string& name) {
  Decoded d = decode(bytes, true, name);
  core::Image out(int(d.h.width), int(d.h.height), 4);
  for (int y = 0; y < out.height; ++y) {
    const std::uint8_t* row = d.pixels.data() + std::size_t(y) * d.h.out_rowbytes;
    for (int x = 0; x < out.width; ++x) {
      std::uint8_t* p = out.at(x, y);
      p[0] = row[3 * x], p[1] = row[3 * x + 1], p[2] = row[3 * x + 2], p[3] = 255;
    }
  }
  return out;
}

std::vector<std::uint8_t> encode_png(const void* pixels, int width, int height, int channels, int bit_depth,
                                     int level, const std::string& name) {
  if (width < 1 || height < 1 || (channels != 1 && channels != 3 && channels != 4) ||
      (bit_depth != 8 && bit_depth != 16))
    throw FileError(name, "cannot encode a " + std::to_string(width) + "x" + std::to_string(height) + " PNG of " +
                              std::to_string(channels) + " channels at " + std::to_string(bit_depth) + " bits");
  std::vector<std::uint8_t> out;
  PngIo io;
  io.out = &out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw FileError(name, "cannot encode the PNG: out of memory");
  }
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_write_struct(png, info); }
  } guard{&png, &info};
  png_set_write_fn(png, &io, write_bytes, flush_nothing);
  const std::size_t row_bytes = std::size_t(width) * std::size_t(channels) * std::size_t(bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y)
    rows[std::size_t(y)] = const_cast<png_bytep>(static_cast<const std::uint8_t*>(pixels) + std::size_t(y) * row_bytes);
  if (!write_all(png, info, {pixels, width, height, channels, bit_depth, level}, rows.data()))
    throw FileError(name, std::string("cannot encode the PNG: ") + io.error);
  return out;
}

}  // namespace telenano::edge
