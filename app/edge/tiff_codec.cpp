#include "app/edge/tiff_codec.hpp"

#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::edge {

namespace {

// libtiff's last error message (its handlers are process-wide): kept for the
// FileError, never printed.
thread_local char g_tiff_message[256] = "";

void on_error(const char* module, const char* fmt, va_list ap) {
  char text[200];
  std::vsnprintf(text, sizeof text, fmt, ap);
  std::snprintf(g_tiff_message, sizeof g_tiff_message, "%s%s%s", module ? module : "", module ? ": " : "", text);
}
void on_warning(const char*, const char*, va_list) {}

void quiet_libtiff() {
  static const bool done = [] {
    TIFFSetErrorHandler(on_error);
    TIFFSetWarningHandler(on_warning);
    return true;
  }();
  (void)done;
}

// Reading from memory: libtiff's client procedures over a byte span.
struct MemoryFile {
  std::span<const std::uint8_t> bytes;
  toff_t pos = 0;
};

tsize_t mem_read(thandle_t h, tdata_t out, tsize_t n) {
  auto* m = static_cast<MemoryFile*>(h);
  if (n < 0 || m->pos >= m->bytes.size()) return 0;
  const auto k = std::min<toff_t>(toff_t(n), m->bytes.size() - m->pos);
  std::memcpy(out, m->bytes.data() + m->pos, std::size_t(k));
  m->pos += k;
  return tsize_t(k);
}
tsize_t mem_write(thandle_t, tdata_t, tsize_t) { return 0; }
toff_t mem_seek(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<MemoryFile*>(h);
  const toff_t base = whence == SEEK_CUR ? m->pos : whence == SEEK_END ? m->bytes.size() : 0;
  m->pos = base + off;
  return m->pos;
}
int mem_close(thandle_t) { return 0; }
toff_t mem_size(thandle_t h) { return static_cast<MemoryFile*>(h)->bytes.size(); }
int mem_map(thandle_t, tdata_t*, toff_t*) { return 0; }
void mem_unmap(thandle_t, tdata_t, toff_t) {}

constexpr std::size_t kMaxSamples = std::size_t(1) << 28;  // as the PNG decoder

struct TiffCloser {
  TIFF* t;
  ~TiffCloser() {
    if (t) TIFFClose(t);
  }
};

}  // namespace

GreyTiff decode_tiff(std::span<const std::uint8_t> bytes, const std::string& path) {
  quiet_libtiff();
  g_tiff_message[0] = 0;
  MemoryFile mem{bytes, 0};
  TIFF* tif = TIFFClientOpen(path.c_str(), "rm", &mem, mem_read, mem_write, mem_seek, mem_close, mem_size, mem_map,
                             mem_unmap);
  const auto fail = [&](const std::string& why) -> FileError {
    return FileError(path, "cannot decode the TIFF: " + why + (g_tiff_message[0] ? std::string(" (") + g_tiff_message + ")" : ""));
  };
  if (!tif) throw fail("not a TIFF file");
  const TiffCloser closer{tif};
  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 1, spp = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG, photometric = 0;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PHOTOMETRIC, &photometric);
  if (TIFFIsTiled(tif)) throw fail("tiled TIFFs are not read (strips only)");
  if (w == 0 || h == 0 || std::size_t(w) * std::size_t(h) > kMaxSamples)
    throw fail(std::to_string(w) + "x" + std::to_string(h) + " pixels (1 to 2^28 read)");
  if (spp < 1 || spp > 4 || (spp > 1 && planar != PLANARCONFIG_CONTIG)) throw fail("unsupported sample layout");
  const bool uint_grey = format == SAMPLEFORMAT_UINT && (bits == 8 || bits == 16);
  const bool float_grey = format == SAMPLEFORMAT_IEEEFP && bits == 32 && spp == 1;
  if (!uint_grey && !float_grey) throw fail("samples are not 8/16-bit unsigned or 32-bit float");
  const bool colour = spp >= 3 && photometric == PHOTOMETRIC_RGB;
  const std::size_t row_values = std::size_t(w) * spp;
  std::vector<std::uint8_t> line(std::max<std::size_t>(std::size_t(TIFFScanlineSize(tif)), row_values * bits / 8));
  GreyTiff out;
  out.width = int(w);
  out.height = int(h);
  out.bits = bits;
  out.values.resize(std::size_t(w) * std::size_t(h));
  for (std::uint32_t r = 0; r < h; ++r) {
    if (TIFFReadScanline(tif, line.data(), r, 0) < 0) throw fail("row " + std::to_string(r) + " cannot be read");
    for (std::uint32_t c = 0; c < w; ++c) {
      const auto sample = [&](std::size_t k) -> float {
        const std::size_t i = std::size_t(c) * spp + k;
        if (bits == 8) return float(line[i]);
        if (bits == 16) {
          std::uint16_t v;
          std::memcpy(&v, line.data() + 2 * i, 2);
          return float(v);
        }
        float v;
        std::memcpy(&v, line.data() + 4 * i, 4);
        return v;
      };
      // Colour to grey as OpenCV did (Rec. 601 luma, rounded for integers).
      out.values[std::size_t(r) * w + c] =
          colour ? std::round(0.299f * sample(0) + 0.587f * sample(1) + 0.114f * sample(2)) : sample(0);
    }
  }
  return out;
}

void encode_tiff_grey16(const std::vector<std::uint16_t>& grey, int width, int height, const std::string& path) {
  quiet_libtiff();
  g_tiff_message[0] = 0;
  if (width <= 0 || height <= 0 || grey.size() != std::size_t(width) * std::size_t(height))
    throw FileError(path, "cannot write the image: raster size mismatch");
  TIFF* tif = TIFFOpen(path.c_str(), "w");
  if (!tif) throw FileError(path, "cannot write the image (folder missing or not writable?)");
  TiffCloser closer{tif};
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(width));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, std::uint32_t(height));
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 16);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_LZW);
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tif, 0));
  std::vector<std::uint16_t> row(static_cast<std::size_t>(width));
  for (int r = 0; r < height; ++r) {
    std::copy_n(grey.begin() + std::ptrdiff_t(r) * width, width, row.begin());
    if (TIFFWriteScanline(tif, row.data(), std::uint32_t(r), 0) < 0)
      throw FileError(path, std::string("cannot write the image: ") + g_tiff_message);
  }
  closer.t = nullptr;
  const bool flushed = TIFFFlush(tif) == 1;
  TIFFClose(tif);
  if (!flushed) throw FileError(path, std::string("cannot write the image (disk full?) ") + g_tiff_message);
}

}  // namespace telenano::edge
