#include "app/edge/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/edge/bitmap_font.hpp"
#include "app/edge/canvas.hpp"
#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"

namespace telenano::edge {

namespace {

// Tick step of 1, 2 or 5 times a power of ten, for about `count` ticks.
double nice_step(double span, int count) {
  const double raw = span / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string tick_text(double v, double step) {
  char buf[32];
  if (std::abs(v) < step * 1e-6) v = 0;
  const double a = std::max(std::abs(v), step);
  if (a >= 1e4 || a < 1e-3)
    std::snprintf(buf, sizeof buf, "%.3g", v);
  else {
    const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

struct Range {
  double lo = 1e300, hi = -1e300;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void finish() {
    if (!(hi >= lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-300 + 1e-12 * std::abs(hi)) {
      const double pad = std::abs(hi) > 0 ? 0.1 * std::abs(hi) : 1.0;
      lo -= pad, hi += pad;
    }
  }
};

// Text sizes in pixels a font cell (app/edge/bitmap_font): tick labels,
// axis labels and the legend; panel titles.
constexpr double kTextScale = 1.25, kTitleScale = 1.5;
// Series lines in pixels (as wide as OpenCV drew them before).
constexpr double kLineWidth = 2.5;
constexpr unsigned kGrid = 0xe1e1e1, kAxis = 0x3c3c3c, kText = 0x1e1e1e;

struct Box {
  int x, y, width, height;
};

void draw_panel(Canvas& img, const PlotPanel& panel, Box area) {
  const int left = 90, right = 20, top = 28, bottom = 42;
  const Box plot{area.x + left, area.y + top, area.width - left - right, area.height - top - bottom};
  Range rx, ry;
  for (const auto& s : panel.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) rx.add(s.x[i]), ry.add(s.y[i]);
  rx.finish(), ry.finish();
  const double ypad = 0.05 * (ry.hi - ry.lo);
  ry.lo -= ypad, ry.hi += ypad;
  auto px = [&](double x) { return plot.x + (x - rx.lo) / (rx.hi - rx.lo) * plot.width; };
  auto py = [&](double y) { return plot.y + plot.height - (y - ry.lo) / (ry.hi - ry.lo) * plot.height; };
  // Grid and ticks: 1-pixel grid lines on whole pixels, labels centred under
  // (x) or right-aligned beside (y) their line.
  const double sx = nice_step(rx.hi - rx.lo, 8), sy = nice_step(ry.hi - ry.lo, 5);
  for (double x = std::ceil(rx.lo / sx) * sx; x <= rx.hi + 1e-9 * sx; x += sx) {
    const int X = static_cast<int>(std::lround(px(x)));
    img.fill_rect(X, plot.y, X + 1, plot.y + plot.height, kGrid);
    const std::string t = tick_text(x, sx);
    draw_text(img, X + 0.5 - text_width(t, kTextScale) / 2, plot.y + plot.height + 15, t, kTextScale, kText);
  }
  for (double y = std::ceil(ry.lo / sy) * sy; y <= ry.hi + 1e-9 * sy; y += sy) {
    const int Y = static_cast<int>(std::lround(py(y)));
    img.fill_rect(plot.x, Y, plot.x + plot.width, Y + 1, kGrid);
    const std::string t = tick_text(y, sy);
    draw_text(img, plot.x - 8 - text_width(t, kTextScale), Y + 0.5 + kFontCapCells * kTextScale / 2, t, kTextScale,
              kText);
  }
  img.outline_rect(plot.x, plot.y, plot.x + plot.width + 1, plot.y + plot.height + 1, kAxis);
  // Series, clipped to the plot; each one stroke (its joints do not darken).
  img.set_clip(plot.x + 1, plot.y + 1, plot.x + plot.width, plot.y + plot.height);
  for (const auto& s : panel.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    double run = 0;  // dash phase along the line, in pixels
    img.begin_layer();
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double bx = px(s.x[i]), by = py(s.y[i]);
      if (s.points) {
        img.disc(bx, by, 2.5, s.rgb);
        continue;
      }
      if (i == 0 || !std::isfinite(s.x[i - 1]) || !std::isfinite(s.y[i - 1])) continue;
      const double ax = px(s.x[i - 1]), ay = py(s.y[i - 1]);
      const bool on = !s.dashed || std::fmod(run, 12.0) < 7.0;
      run += std::hypot(bx - ax, by - ay);
      if (on) img.line(ax, ay, bx, by, kLineWidth, s.rgb);
    }
    img.end_layer(s.rgb);
  }
  img.reset_clip();
  // Title, axis labels and the legend (right-aligned on the title's line).
  draw_text(img, plot.x, area.y + 18, panel.title, kTitleScale, kText);
  draw_text(img, plot.x + plot.width / 2.0 - text_width(panel.x_label, kTextScale) / 2, plot.y + plot.height + 34,
            panel.x_label, kTextScale, kText);
  draw_text(img, area.x + 4, area.y + 18, panel.y_label, kTextScale, kText);
  double lx = plot.x + plot.width - 10;
  for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
    if (it->label.empty()) continue;
    lx -= text_width(it->label, kTextScale) + 40;
    const double ly = area.y + 14.5;
    img.begin_layer();
    if (it->dashed) {
      img.line(lx, ly, lx + 9, ly, kLineWidth, it->rgb);
      img.line(lx + 15, ly, lx + 24, ly, kLineWidth, it->rgb);
    } else if (it->points) {
      img.disc(lx + 12, ly, 3.0, it->rgb);
    } else {
      img.line(lx, ly, lx + 24, ly, kLineWidth, it->rgb);
    }
    img.end_layer(it->rgb);
    draw_text(img, lx + 30, ly + kFontCapCells * kTextScale / 2, it->label, kTextScale, kText);
  }
}

}  // namespace

void write_plot_png(const std::string& path, const std::vector<PlotPanel>& panels, int width, int panel_height) {
  Canvas img(width, panel_height * std::max<int>(1, int(panels.size())), 0xffffff);
  for (std::size_t i = 0; i < panels.size(); ++i) draw_panel(img, panels[i], Box{0, int(i) * panel_height, width, panel_height});
  // RGB at zlib level 9 (as OpenCV's imwrite wrote the plots before).
  core::write_file_atomically(path, encode_png(img.pixels().data(), img.width(), img.height(), 3, 8, 9, path));
}

}  // namespace telenano::edge
