#include "app/edge/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "app/edge/png_codec.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"

namespace telenano::edge {

namespace {

cv::Scalar bgr(unsigned rgb) { return cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff); }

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

void draw_panel(cv::Mat& img, const PlotPanel& panel, cv::Rect area) {
  const int left = 90, right = 20, top = 28, bottom = 42;
  const cv::Rect plot(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom);
  Range rx, ry;
  for (const auto& s : panel.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) rx.add(s.x[i]), ry.add(s.y[i]);
  rx.finish(), ry.finish();
  const double ypad = 0.05 * (ry.hi - ry.lo);
  ry.lo -= ypad, ry.hi += ypad;
  auto px = [&](double x) { return plot.x + (x - rx.lo) / (rx.hi - rx.lo) * plot.width; };
  auto py = [&](double y) { return plot.y + plot.height - (y - ry.lo) / (ry.hi - ry.lo) * plot.height; };
  const cv::Scalar grid(225, 225, 225), axis(60, 60, 60), text(30, 30, 30);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks.
  const double sx = nice_step(rx.hi - rx.lo, 8), sy = nice_step(ry.hi - ry.lo, 5);
  for (double x = std::ceil(rx.lo / sx) * sx; x <= rx.hi + 1e-9 * sx; x += sx) {
    const int X = static_cast<int>(std::lround(px(x)));
    cv::line(img, {X, plot.y}, {X, plot.y + plot.height}, grid, 1);
    const std::string t = tick_text(x, sx);
    cv::putText(img, t, {X - 4 * int(t.size()), plot.y + plot.height + 16}, font, 0.4, text, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(ry.lo / sy) * sy; y <= ry.hi + 1e-9 * sy; y += sy) {
    const int Y = static_cast<int>(std::lround(py(y)));
    cv::line(img, {plot.x, Y}, {plot.x + plot.width, Y}, grid, 1);
    const std::string t = tick_text(y, sy);
    cv::putText(img, t, {plot.x - 8 - 7 * int(t.size()), Y + 4}, font, 0.4, text, 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, axis, 1);
  // Series, clipped to the plot.
  cv::Mat roi = img(plot);
  for (const auto& s : panel.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const cv::Scalar c = bgr(s.rgb);
    double run = 0;  // dash phase along the line, in pixels
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point2d b(px(s.x[i]) - plot.x, py(s.y[i]) - plot.y);
      if (s.points) {
        cv::circle(roi, b, 2, c, cv::FILLED, cv::LINE_AA);
        continue;
      }
      if (i == 0 || !std::isfinite(s.x[i - 1]) || !std::isfinite(s.y[i - 1])) continue;
      const cv::Point2d a(px(s.x[i - 1]) - plot.x, py(s.y[i - 1]) - plot.y);
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const bool on = !s.dashed || std::fmod(run, 12.0) < 7.0;
      run += len;
      if (on) cv::line(roi, cv::Point(cvRound(a.x * 4), cvRound(a.y * 4)), cv::Point(cvRound(b.x * 4), cvRound(b.y * 4)), c,
                       2, cv::LINE_AA, 2);
    }
  }
  // Labels and legend.
  cv::putText(img, panel.title, {plot.x, area.y + 18}, font, 0.5, text, 1, cv::LINE_AA);
  cv::putText(img, panel.x_label, {plot.x + plot.width / 2 - 4 * int(panel.x_label.size()), plot.y + plot.height + 34},
              font, 0.45, text, 1, cv::LINE_AA);
  cv::putText(img, panel.y_label, {area.x + 4, area.y + 18}, font, 0.42, text, 1, cv::LINE_AA);
  int lx = plot.x + plot.width - 10;
  for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
    if (it->label.empty()) continue;
    const int w = 9 * int(it->label.size()) + 34;
    lx -= w;
    const int ly = area.y + 14;
    if (it->dashed) {
      cv::line(img, {lx, ly}, {lx + 9, ly}, bgr(it->rgb), 2, cv::LINE_AA);
      cv::line(img, {lx + 14, ly}, {lx + 24, ly}, bgr(it->rgb), 2, cv::LINE_AA);
    } else if (it->points) {
      cv::circle(img, {lx + 12, ly}, 3, bgr(it->rgb), cv::FILLED, cv::LINE_AA);
    } else {
      cv::line(img, {lx, ly}, {lx + 24, ly}, bgr(it->rgb), 2, cv::LINE_AA);
    }
    cv::putText(img, it->label, {lx + 28, ly + 4}, font, 0.42, text, 1, cv::LINE_AA);
  }
}

}  // namespace

void write_plot_png(const std::string& path, const std::vector<PlotPanel>& panels, int width, int panel_height) {
  cv::Mat img(panel_height * std::max<int>(1, int(panels.size())), width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(img, panels[i], cv::Rect(0, int(i) * panel_height, width, panel_height));
  // OpenCV draws BGR; the file is RGB at zlib level 9 (as imwrite wrote it).
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  core::write_file_atomically(path, encode_png(rgb.data, rgb.cols, rgb.rows, 3, 8, 9, path));
}

}  // namespace telenano::edge
