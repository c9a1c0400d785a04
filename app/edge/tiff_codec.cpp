#include "app/edge/tiff_codec.hpp"

#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>

#include "physics/core/error.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::edge {

namespace {

// The biggest block libtiff may allocate at once (a strip, a tile, a tag
// array): a real image's strip is far smaller; a damaged count is not.
constexpr tmsize_t kMaxSingleAlloc = tmsize_t(256) << 20;

// The file in memory, for libtiff's client I/O (read or write).
struct MemIo {
  std::span<const std::uint8_t> in;
  std::vector<std::uint8_t>* out = nullptr;
  std::uint64_t pos = 0;
  char error[200] = {};
  std::uint64_t size() const { return out ? out->size() : in.size(); }
};

int on_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* io = static_cast<MemIo*>(user);
  if (io->error[0] == 0) {  // the first error is the cause; later ones follow from it
    char text[160];
    std::vsnprintf(text, sizeof text, fmt, ap);
    std::snprintf(io->error, sizeof io->error, "%s%s%s", module ? module : "", module ? ": " : "", text);
  }
  return 1;  // handled: nothing reaches stderr
}

// Warnings (unknown tags, odd values) do not stop the read; stderr stays clean.
int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

tmsize_t io_read(thandle_t h, void* buf, tmsize_t n) {
  auto* io = static_cast<MemIo*>(h);
  if (io->out || io->pos >= io->in.size() || n <= 0) return 0;
  const std::uint64_t count = std::min<std::uint64_t>(std::uint64_t(n), io->in.size() - io->pos);
  std::memcpy(buf, io->in.data() + io->pos, count);
  io->pos += count;
  return tmsize_t(count);
}

tmsize_t io_write(thandle_t h, void* buf, tmsize_t n) {
  auto* io = static_cast<MemIo*>(h);
  if (!io->out || n < 0) return -1;
  try {
    if (io->out->size() < io->pos + std::uint64_t(n)) io->out->resize(io->pos + std::uint64_t(n));
  } catch (...) {
    return -1;
  }
  if (n > 0) std::memcpy(io->out->data() + io->pos, buf, std::size_t(n));
  io->pos += std::uint64_t(n);
  return n;
}

toff_t io_seek(thandle_t h, toff_t off, int whence) {
  auto* io = static_cast<MemIo*>(h);
  std::uint64_t base = whence == SEEK_CUR ? io->pos : whence == SEEK_END ? io->size() : 0;
  io->pos = base + off;
  return io->pos;
}

int io_close(thandle_t) { return 0; }
toff_t io_size(thandle_t h) { return static_cast<MemIo*>(h)->size(); }
int io_map(thandle_t h, void** base, toff_t* size) {
  auto* io = static_cast<MemIo*>(h);
  if (io->out) return 0;
  *base = const_cast<std::uint8_t*>(io->in.data());
  *size = io->in.size();
  return 1;
}
void io_unmap(thandle_t, void*, toff_t) {}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

TiffPtr open_tiff(MemIo& io, const char* mode, const std::string& name) {
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  if (!opts) throw FileError(name, "cannot open the TIFF: out of memory");
  TIFFOpenOptionsSetErrorHandlerExtR(opts, on_error, &io);
  TIFFOpenOptionsSetWarningHandlerExtR(opts, on_warning, &io);
  TIFFOpenOptionsSetMaxSingleMemAlloc(opts, kMaxSingleAlloc);
  TIFF* t = TIFFClientOpenExt(name.c_str(), mode, &io, io_read, io_write, io_seek, io_close, io_size, io_map,
                              io_unmap, opts);
  TIFFOpenOptionsFree(opts);
  return TiffPtr(t);
}

[[noreturn]] void fail(const MemIo& io, const std::string& name, const std::string& what) {
  throw FileError(name, "cannot decode the TIFF: " + what + (io.error[0] ? std::string(" (") + io.error + ")" : ""));
}

// Every pixel of a contiguous image, `bytes_per_pixel` each, into `dest`
// (width*height pixels), from strips or tiles.
void read_pixels(TIFF* tif, MemIo& io, const std::string& name, std::uint32_t w, std::uint32_t h,
                 std::size_t bytes_per_pixel, std::uint8_t* dest) {
  const std::size_t row_bytes = std::size_t(w) * bytes_per_pixel;
  if (!TIFFIsTiled(tif)) {
    if (std::size_t(TIFFScanlineSize64(tif)) != row_bytes) fail(io, name, "unexpected scanline size");
    for (std::uint32_t y = 0; y < h; ++y)
      if (TIFFReadScanline(tif, dest + std::size_t(y) * row_bytes, y, 0) < 0)
        fail(io, name, "row " + std::to_string(y) + " cannot be read");
    return;
  }
  std::uint32_t tw = 0, th = 0;
  TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
  TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
  if (tw == 0 || th == 0) fail(io, name, "tile size is zero");
  const tmsize_t tile_bytes = TIFFTileSize(tif);
  if (tile_bytes <= 0 || std::uint64_t(tile_bytes) != std::uint64_t(tw) * th * bytes_per_pixel)
    fail(io, name, "unexpected tile size");
  std::vector<std::uint8_t> tile(static_cast<std::size_t>(tile_bytes));
  for (std::uint32_t ty = 0; ty < h; ty += th)
    for (std::uint32_t tx = 0; tx < w; tx += tw) {
      if (TIFFReadTile(tif, tile.data(), tx, ty, 0, 0) < 0) fail(io, name, "a tile cannot be read");
      const std::uint32_t cols = std::min(tw, w - tx), rows = std::min(th, h - ty);
      for (std::uint32_t r = 0; r < rows; ++r)
        std::memcpy(dest + (std::size_t(ty + r) * w + tx) * bytes_per_pixel,
                    tile.data() + std::size_t(r) * tw * bytes_per_pixel, std::size_t(cols) * bytes_per_pixel);
    }
}

}  // namespace

bool is_tiff(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 8) return false;
  const bool le = bytes[0] == 'I' && bytes[1] == 'I' && (bytes[2] == 42 || bytes[2] == 43) && bytes[3] == 0;
  const bool be = bytes[0] == 'M' && bytes[1] == 'M' && bytes[2] == 0 && (bytes[3] == 42 || bytes[3] == 43);
  return le || be;
}

GreyRaster decode_tiff_grey(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (!is_tiff(bytes)) throw FileError(name, 0, "not a TIFF file (no TIFF header)");
  MemIo io;
  io.in = bytes;
  TiffPtr tif = open_tiff(io, "r", name);
  if (!tif) fail(io, name, "the header is unreadable");
  std::uint32_t w = 0, h = 0;
  std::uint16_t bps = 1, spp = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG, photometric = 0;
  if (!TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w) || !TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h) || w == 0 ||
      h == 0)
    fail(io, name, "no image size");
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bps);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  TIFFGetField(tif.get(), TIFFTAG_PHOTOMETRIC, &photometric);
  if (std::uint64_t(w) * h > core::kMaxSamples)
    throw FileError(name, "TIFF of " + std::to_string(w) + "x" + std::to_string(h) + " pixels exceeds the limit of 2^28");
  // The pixels must fit in the file: stored as they are, they are in it;
  // compressed (LZW, deflate, PackBits), by at most ~4096:1. A damaged
  // header claiming more (a Park TIFF with 7 bytes changed: 256 x 524544)
  // is refused before anything is allocated for it.
  std::uint16_t compression = COMPRESSION_NONE;
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_COMPRESSION, &compression);
  const std::uint64_t raw_bytes = (std::uint64_t(w) * h * bps * spp + 7) / 8;
  const std::uint64_t room = compression == COMPRESSION_NONE ? bytes.size() : 4096 * std::uint64_t(bytes.size());
  if (raw_bytes > room)
    throw FileError(name, "TIFF of " + std::to_string(w) + "x" + std::to_string(h) + " pixels (" +
                              std::to_string(raw_bytes) + " bytes of samples) cannot be held in " +
                              std::to_string(bytes.size()) + " bytes (damaged header)");

  GreyRaster r;
  r.width = int(w);
  r.height = int(h);
  const bool contig = planar == PLANARCONFIG_CONTIG || spp == 1;
  if (bps == 32 && spp == 1 && format == SAMPLEFORMAT_IEEEFP) {
    r.bits = 32;
    r.values.resize(r.area());
    read_pixels(tif.get(), io, name, w, h, 4, reinterpret_cast<std::uint8_t*>(r.values.data()));
  } else if (bps == 16 && format == SAMPLEFORMAT_UINT && contig && (spp == 1 || spp == 3 || spp == 4) &&
             (photometric == PHOTOMETRIC_MINISBLACK || photometric == PHOTOMETRIC_RGB)) {
    r.bits = 16;
    if (spp == 1) {
      r.levels.resize(r.area());
      read_pixels(tif.get(), io, name, w, h, 2, reinterpret_cast<std::uint8_t*>(r.levels.data()));
    } else {
      std::vector<std::uint16_t> rgb(r.area() * spp);
      read_pixels(tif.get(), io, name, w, h, 2 * std::size_t(spp), reinterpret_cast<std::uint8_t*>(rgb.data()));
      r.levels.resize(r.area());
      for (std::size_t k = 0; k < r.area(); ++k)
        r.levels[k] = grey_of_rgb(rgb[k * spp], rgb[k * spp + 1], rgb[k * spp + 2]);
    }
  } else if (bps <= 8) {
    // libtiff's RGBA reader handles every 8-bit-or-less layout (palette,
    // min-is-white, YCbCr, ...); each pixel then goes to grey.
    std::vector<std::uint32_t> rgba(r.area());
    if (!TIFFReadRGBAImageOriented(tif.get(), w, h, rgba.data(), ORIENTATION_TOPLEFT, 0))
      fail(io, name, "its pixels cannot be read");
    r.bits = 8;
    r.levels.resize(r.area());
    for (std::size_t k = 0; k < r.area(); ++k)
      r.levels[k] = grey_of_rgb(TIFFGetR(rgba[k]), TIFFGetG(rgba[k]), TIFFGetB(rgba[k]));
  } else {
    throw FileError(name, "TIFF of " + std::to_string(bps) + "-bit samples x " + std::to_string(spp) +
                              " is not 8-bit, 16-bit or 32-bit float grey");
  }
  return r;
}

std::vector<std::uint8_t> encode_tiff_grey16(const std::uint16_t* levels, int width, int height,
                                             const std::string& name) {
  std::vector<std::uint8_t> out;
  MemIo io;
  io.out = &out;
  {
    TiffPtr tif = open_tiff(io, "w", name);
    if (!tif) throw FileError(name, std::string("cannot encode the TIFF: ") + io.error);
    // The fields and their order are OpenCV's TiffEncoder (8 KiB strips).
    const std::size_t row_bytes = std::size_t(width) * 2;
    const int rows_per_strip = std::max(1, std::min(height, int((1 << 13) / row_bytes)));
    const bool set = TIFFSetField(tif.get(), TIFFTAG_IMAGEWIDTH, width) &&
                     TIFFSetField(tif.get(), TIFFTAG_IMAGELENGTH, height) &&
                     TIFFSetField(tif.get(), TIFFTAG_BITSPERSAMPLE, 16) &&
                     TIFFSetField(tif.get(), TIFFTAG_COMPRESSION, COMPRESSION_LZW) &&
                     TIFFSetField(tif.get(), TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK) &&
                     TIFFSetField(tif.get(), TIFFTAG_SAMPLESPERPIXEL, 1) &&
                     TIFFSetField(tif.get(), TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
                     TIFFSetField(tif.get(), TIFFTAG_ROWSPERSTRIP, rows_per_strip) &&
                     TIFFSetField(tif.get(), TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) &&
                     TIFFSetField(tif.get(), TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL);
    if (!set) throw FileError(name, std::string("cannot encode the TIFF: ") + io.error);
    // TIFFWriteScanline may change its buffer (the predictor): a copy per row.
    std::vector<std::uint16_t> row(static_cast<std::size_t>(width));
    for (int y = 0; y < height; ++y) {
      std::memcpy(row.data(), levels + std::size_t(y) * std::size_t(width), row_bytes);
      if (TIFFWriteScanline(tif.get(), row.data(), std::uint32_t(y), 0) < 0)
        throw FileError(name, std::string("cannot encode the TIFF: ") + io.error);
    }
    if (!TIFFWriteDirectory(tif.get())) throw FileError(name, std::string("cannot encode the TIFF: ") + io.error);
  }  // TIFFClose
  return out;
}

}  // namespace telenano::edge
