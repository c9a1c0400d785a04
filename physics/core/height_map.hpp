// HeightMap: one channel of an AFM scan, in SI units, with its physical size.
// Samples are row-major; row 0 is the top row of the image and x grows to the
// right, y down the rows (Gwyddion's convention). Sample (col,row) sits at the
// centre of its pixel: x = xoff + (col + 0.5)·dx, y = yoff + (row + 0.5)·dy.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace telenano::core {

// Refuse maps with more samples than this (2^28): readers check it before
// allocating so that a hostile size field cannot exhaust memory.
inline constexpr std::size_t kMaxSamples = std::size_t(1) << 28;

struct HeightMap {
  int xres = 0;  // samples per row
  int yres = 0;  // rows
  double xreal_m = 0.0;  // physical width of the whole map
  double yreal_m = 0.0;  // physical height of the whole map
  double xoff_m = 0.0;   // position of the left edge
  double yoff_m = 0.0;   // position of the top edge
  std::string xy_unit = "m";  // lateral unit (always metres once imported)
  std::string z_unit = "m";   // SI unit of the values: m, A, V, N, deg, ...
  std::string title;
  std::map<std::string, std::string> metadata;
  std::vector<double> data;  // xres*yres values in z_unit
  // The file's own number for this channel (N of /N/data in a .gwy, which
  // need not count from 0); -1 when the format has none.
  long channel_id = -1;

  HeightMap() = default;
  // A zero-filled map of the given shape and size.
  HeightMap(int xres, int yres, double xreal_m, double yreal_m);

  std::size_t size() const { return data.size(); }
  bool empty() const { return data.empty(); }
  double dx_m() const { return xres > 0 ? xreal_m / xres : 0.0; }
  double dy_m() const { return yres > 0 ? yreal_m / yres : 0.0; }
  double& at(int col, int row) { return data[std::size_t(row) * std::size_t(xres) + std::size_t(col)]; }
  double at(int col, int row) const { return data[std::size_t(row) * std::size_t(xres) + std::size_t(col)]; }
  // Physical coordinates of a sample centre.
  double x_of_col(double col) const { return xoff_m + (col + 0.5) * dx_m(); }
  double y_of_row(double row) const { return yoff_m + (row + 0.5) * dy_m(); }

  // Throws telenano::InputError when the shape, size or data are inconsistent.
  void validate() const;
  // The same without the samples (a map whose samples are streamed): the
  // shape, the physical size and the offsets.
  void validate_header() const;
};

// A file's worth of channels (topography, deflection, current, ...).
struct AfmFile {
  std::string path;
  std::string format;  // "gwy", "gsf", "txt", ..., or the Gwyddion name for imports
  std::vector<HeightMap> channels;
  // What a reader noticed but did not refuse (NaN/Inf samples, ...): one line
  // each, naming the channel and the byte offset. The CLI prints them on stderr.
  std::vector<std::string> warnings;
};

}  // namespace telenano::core
