// A small RGB raster to draw plots on without a graphics library (issue 12:
// OpenCV's drawing pulled OpenBLAS, TBB, X11 ... into the front): crisp
// rectangles, anti-aliased lines of any width, filled discs, with a clip
// rectangle. Coverage is analytic: a pixel's share of a shape is estimated
// from the distance of its centre to the shape's edge (a one-pixel ramp), and
// the shape's colour is blended over the pixel by that share.
//
// Shapes drawn between begin_layer() and end_layer() are one stroke: each
// pixel keeps the largest coverage any of them gave it, and is blended once
// at end_layer(), so the joints of a polyline or the strokes of a glyph do not
// darken where they overlap. Non-finite coordinates are ignored.
#pragma once

#include <cstdint>
#include <vector>

namespace telenano::edge {

class Canvas {
 public:
  // width x height pixels of colour `rgb` (0xRRGGBB).
  Canvas(int width, int height, unsigned rgb);

  int width() const { return width_; }
  int height() const { return height_; }
  // Rows top to bottom, 3 bytes a pixel (R, G, B).
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  // The pixel (x, y) as 0xRRGGBB.
  unsigned at(int x, int y) const;

  // Drawing is limited to x0 <= x < x1, y0 <= y < y1 (whole pixels).
  void set_clip(int x0, int y0, int x1, int y1);
  void reset_clip() { set_clip(0, 0, width_, height_); }

  // The axis-aligned rectangle [x0, x1) x [y0, y1) in pixel coordinates
  // (pixel (i, j) spans [i, i+1) x [j, j+1)); each pixel is covered by its
  // area inside the rectangle, so whole-pixel edges stay crisp.
  void fill_rect(double x0, double y0, double x1, double y1, unsigned rgb);
  // A 1-pixel crisp outline just inside [x0, x1) x [y0, y1), whole pixels.
  void outline_rect(int x0, int y0, int x1, int y1, unsigned rgb);
  // The segment from a to b, `width_px` wide, with round ends.
  void line(double ax, double ay, double bx, double by, double width_px, unsigned rgb);
  // A filled disc of radius `radius_px` centred at (cx, cy).
  void disc(double cx, double cy, double radius_px, unsigned rgb);

  // One stroke (see above): shapes between the two calls take end_layer's colour.
  void begin_layer();
  void end_layer(unsigned rgb);

 private:
  void cover(int x, int y, double share, unsigned rgb);
  void blend(int x, int y, double share, unsigned rgb);

  int width_, height_;
  int clip_x0_ = 0, clip_y0_ = 0, clip_x1_ = 0, clip_y1_ = 0;
  std::vector<std::uint8_t> pixels_;
  // The open layer's coverage and the box it touched (empty when none is open).
  std::vector<float> layer_;
  bool in_layer_ = false;
  int lx0_ = 0, ly0_ = 0, lx1_ = 0, ly1_ = 0;
};

}  // namespace telenano::edge
