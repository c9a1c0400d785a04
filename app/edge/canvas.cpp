#include "app/edge/canvas.hpp"

#include <algorithm>
#include <cmath>

namespace telenano::edge {

namespace {

bool finite(double a, double b) { return std::isfinite(a) && std::isfinite(b); }

// Share of a pixel whose centre lies `d` pixels inside (> 0) or outside (< 0)
// a shape's edge: a linear ramp one pixel wide, the box filter's value for a
// straight edge crossing the pixel along an axis.
double ramp(double d) { return std::clamp(d + 0.5, 0.0, 1.0); }

// floor(v) or ceil(v) as a pixel index within [lo, hi], clamped before the
// conversion (a double beyond int's range does not convert).
int floor_in(double v, int lo, int hi) { return int(std::clamp(std::floor(v), double(lo), double(hi))); }
int ceil_in(double v, int lo, int hi) { return int(std::clamp(std::ceil(v), double(lo), double(hi))); }

// Length of [a0, a1) inside the pixel [i, i+1).
double overlap(double a0, double a1, int i) { return std::max(0.0, std::min(a1, i + 1.0) - std::max(a0, double(i))); }

}  // namespace

Canvas::Canvas(int width, int height, unsigned rgb)
    : width_(std::max(0, width)), height_(std::max(0, height)),
      pixels_(std::size_t(width_) * std::size_t(height_) * 3) {
  for (std::size_t k = 0; k < pixels_.size(); k += 3) {
    pixels_[k] = std::uint8_t(rgb >> 16), pixels_[k + 1] = std::uint8_t(rgb >> 8), pixels_[k + 2] = std::uint8_t(rgb);
  }
  reset_clip();
}

unsigned Canvas::at(int x, int y) const {
  const std::uint8_t* p = &pixels_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  return unsigned(p[0]) << 16 | unsigned(p[1]) << 8 | p[2];
}

void Canvas::set_clip(int x0, int y0, int x1, int y1) {
  clip_x0_ = std::clamp(x0, 0, width_), clip_x1_ = std::clamp(x1, clip_x0_, width_);
  clip_y0_ = std::clamp(y0, 0, height_), clip_y1_ = std::clamp(y1, clip_y0_, height_);
}

void Canvas::blend(int x, int y, double share, unsigned rgb) {
  std::uint8_t* p = &pixels_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  const double c[3] = {double((rgb >> 16) & 0xff), double((rgb >> 8) & 0xff), double(rgb & 0xff)};
  for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::lround(p[k] + share * (c[k] - p[k])));
}

void Canvas::cover(int x, int y, double share, unsigned rgb) {
  if (share <= 0 || x < clip_x0_ || x >= clip_x1_ || y < clip_y0_ || y >= clip_y1_) return;
  if (!in_layer_) return blend(x, y, std::min(share, 1.0), rgb);
  float& a = layer_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
  a = std::max(a, float(std::min(share, 1.0)));
  lx0_ = std::min(lx0_, x), lx1_ = std::max(lx1_, x + 1);
  ly0_ = std::min(ly0_, y), ly1_ = std::max(ly1_, y + 1);
}

void Canvas::begin_layer() {
  // Allocated once; end_layer() leaves it zero again.
  if (layer_.empty()) layer_.assign(std::size_t(width_) * std::size_t(height_), 0.0f);
  in_layer_ = true;
  lx0_ = width_, ly0_ = height_, lx1_ = 0, ly1_ = 0;
}

void Canvas::end_layer(unsigned rgb) {
  in_layer_ = false;
  for (int y = ly0_; y < ly1_; ++y)
    for (int x = lx0_; x < lx1_; ++x) {
      float& a = layer_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
      if (a > 0) blend(x, y, a, rgb);
      a = 0;
    }
}

void Canvas::fill_rect(double x0, double y0, double x1, double y1, unsigned rgb) {
  if (!finite(x0, y0) || !finite(x1, y1)) return;
  const int i0 = floor_in(x0, clip_x0_, clip_x1_), i1 = ceil_in(x1, clip_x0_, clip_x1_);
  const int j0 = floor_in(y0, clip_y0_, clip_y1_), j1 = ceil_in(y1, clip_y0_, clip_y1_);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) cover(i, j, overlap(x0, x1, i) * overlap(y0, y1, j), rgb);
}

void Canvas::outline_rect(int x0, int y0, int x1, int y1, unsigned rgb) {
  fill_rect(x0, y0, x1, y0 + 1, rgb);
  fill_rect(x0, y1 - 1, x1, y1, rgb);
  fill_rect(x0, y0 + 1, x0 + 1, y1 - 1, rgb);
  fill_rect(x1 - 1, y0 + 1, x1, y1 - 1, rgb);
}

void Canvas::line(double ax, double ay, double bx, double by, double width_px, unsigned rgb) {
  if (!finite(ax, ay) || !finite(bx, by) || !(width_px > 0) || !std::isfinite(width_px)) return;
  const double h = width_px / 2;
  // Only the pixels near the clip rectangle can be drawn; a segment far
  // outside it (a huge coordinate) costs nothing.
  const int i0 = floor_in(std::min(ax, bx) - h - 1, clip_x0_, clip_x1_);
  const int i1 = ceil_in(std::max(ax, bx) + h + 1, clip_x0_, clip_x1_);
  const int j0 = floor_in(std::min(ay, by) - h - 1, clip_y0_, clip_y1_);
  const int j1 = ceil_in(std::max(ay, by) + h + 1, clip_y0_, clip_y1_);
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      // Distance from the pixel centre to the segment (a capsule's edge is h from it).
      const double px = i + 0.5 - ax, py = j + 0.5 - ay;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      cover(i, j, ramp(h - std::hypot(px - t * dx, py - t * dy)), rgb);
    }
}

void Canvas::disc(double cx, double cy, double radius_px, unsigned rgb) { line(cx, cy, cx, cy, 2 * radius_px, rgb); }

}  // namespace telenano::edge
