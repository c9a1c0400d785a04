#include "app/edge/png_codec.hpp"

#include <png.h>

#include <bit>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::edge {

namespace {

// libpng reports errors by longjmp to the setjmp of the call that failed.
// The functions that call setjmp (read_header, read_rows, write_all) hold
// only trivially destructible locals, so the jump skips no destructor; the
// C++ around them owns the buffers and the png structs.
struct PngIo {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0, pos = 0;
  char message[200] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* io = static_cast<PngIo*>(png_get_error_ptr(png));
  std::snprintf(io->message, sizeof io->message, "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // a warning is not a failure; the CLI prints nothing

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (n > io->size - io->pos) png_error(png, "the file ends inside the image");
  std::memcpy(out, io->data + io->pos, n);
  io->pos += n;
}

// The largest image decoded: 2^28 samples (a 16384x16384 grey map), so a
// small file that claims a huge size fails here instead of exhausting memory.
constexpr std::size_t kMaxSamples = std::size_t(1) << 28;

bool read_header(png_structp png, png_infop info, PngTarget target, int* w, int* h, int* channels, int* bits) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 1u << 16, 1u << 16);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  const bool is_colour = (color & PNG_COLOR_MASK_COLOR) != 0;
  if (target == PngTarget::grey && is_colour) png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  if (target == PngTarget::rgb8) {
    if (depth == 16) png_set_strip_16(png);
    if (!is_colour) png_set_gray_to_rgb(png);
  }
  if (std::endian::native == std::endian::little) png_set_swap(png);  // 16-bit samples in host order
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *w = int(png_get_image_width(png, info));
  *h = int(png_get_image_height(png, info));
  *channels = png_get_channels(png, info);
  *bits = png_get_bit_depth(png, info);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

bool write_all(png_structp png, png_infop info, std::FILE* f, const Raster* r, int level, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_set_compression_level(png, level);
  png_set_IHDR(png, info, png_uint_32(r->width), png_uint_32(r->height), r->bits,
               r->channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (r->bits == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

Raster decode_png(std::span<const std::uint8_t> bytes, const std::string& path, PngTarget target) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw FileError(path, "not a PNG file");
  PngIo io{bytes.data(), bytes.size(), 8, ""};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  struct Guard {
    png_structp* png;
    png_infop* info;
    ~Guard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};
  if (!png || !info) throw FileError(path, "cannot start the PNG decoder (out of memory)");
  png_set_read_fn(png, &io, read_bytes);
  png_set_sig_bytes(png, 8);
  Raster r;
  if (!read_header(png, info, target, &r.width, &r.height, &r.channels, &r.bits))
    throw FileError(path, std::string("cannot decode the PNG: ") + io.message);
  const std::size_t count = std::size_t(r.width) * std::size_t(r.height) * std::size_t(r.channels);
  if (r.width <= 0 || r.height <= 0 || count > kMaxSamples)
    throw FileError(path, "the PNG is " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                              " pixels: more than telenano decodes (2^28 samples)");
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  std::vector<std::uint8_t> buffer(row_bytes * std::size_t(r.height));
  std::vector<png_bytep> rows(std::size_t(r.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = buffer.data() + y * row_bytes;
  if (!read_rows(png, info, rows.data())) throw FileError(path, std::string("cannot decode the PNG: ") + io.message);
  r.samples.resize(count);
  if (r.bits == 16) std::memcpy(r.samples.data(), buffer.data(), count * 2);
  else
    for (std::size_t y = 0, k = 0; y < rows.size(); ++y)
      for (std::size_t x = 0; x < std::size_t(r.width) * std::size_t(r.channels); ++x) r.samples[k++] = rows[y][x];
  return r;
}

void encode_png(const Raster& r, const std::string& path, int level) {
  if ((r.channels != 1 && r.channels != 3) || (r.bits != 8 && r.bits != 16) || (r.bits == 16 && r.channels != 1) ||
      r.width <= 0 || r.height <= 0 ||
      r.samples.size() != std::size_t(r.width) * std::size_t(r.height) * std::size_t(r.channels))
    throw FileError(path, "cannot write PNG: only 8-bit grey or RGB and 16-bit grey rasters are written");
  // Rows as libpng wants them: bytes for 8 bits, host-order 16-bit words.
  std::vector<std::uint8_t> narrow;
  const std::size_t row_values = std::size_t(r.width) * std::size_t(r.channels);
  if (r.bits == 8) {
    narrow.resize(r.samples.size());
    for (std::size_t k = 0; k < narrow.size(); ++k) narrow[k] = std::uint8_t(r.samples[k]);
  }
  std::vector<png_bytep> rows(std::size_t(r.height));
  for (std::size_t y = 0; y < rows.size(); ++y)
    rows[y] = r.bits == 8 ? narrow.data() + y * row_values
                          : reinterpret_cast<png_bytep>(const_cast<std::uint16_t*>(r.samples.data() + y * row_values));
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw FileError(path, "cannot write PNG (folder missing or not writable?)");
  PngIo io;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = png && info && write_all(png, info, f, &r, level, rows.data());
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(f) == 0;
  if (!ok) throw FileError(path, std::string("cannot write PNG: ") + io.message);
  if (!closed) throw FileError(path, "cannot write PNG (disk full?)");
}

}  // namespace telenano::edge
