#include "app/vision/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace telenano::vision {

namespace {

constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
constexpr double kOne = 1 << kShift;

cv::Mat wrap(core::Image& img) {
  return cv::Mat(img.height, img.width, img.channels == 4 ? CV_8UC4 : CV_8UC3, img.pixels.data());
}

cv::Scalar colour_of(const core::Image& img, Rgb c) {
  // core::Image is RGB(A) in memory; OpenCV draws channel by index.
  return img.channels == 4 ? cv::Scalar(c.r, c.g, c.b, 255) : cv::Scalar(c.r, c.g, c.b);
}

// Continuous pixel -> OpenCV's fixed-point centre coordinates.
cv::Point fix(const Eigen::Vector2d& p) {
  return cv::Point(int(std::lround((p.x() - 0.5) * kOne)), int(std::lround((p.y() - 0.5) * kOne)));
}

}  // namespace

void draw_circle(core::Image& img, const Eigen::Vector2d& c, double radius, Rgb colour, int thickness, bool dashed) {
  if (img.empty()) return;
  cv::Mat m = wrap(img);
  if (!dashed) {
    cv::circle(m, fix(c), int(std::lround(radius * kOne)), colour_of(img, colour), thickness, cv::LINE_AA, kShift);
    return;
  }
  const int segments = std::max(12, int(radius));
  for (int k = 0; k < segments; k += 2) {
    const double a0 = 2 * M_PI * k / segments, a1 = 2 * M_PI * (k + 1) / segments;
    draw_line(img, c + radius * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
              c + radius * Eigen::Vector2d(std::cos(a1), std::sin(a1)), colour, thickness);
  }
}

void draw_cross(core::Image& img, const Eigen::Vector2d& c, double s, Rgb colour, int thickness) {
  draw_line(img, c - Eigen::Vector2d(s, 0), c + Eigen::Vector2d(s, 0), colour, thickness);
  draw_line(img, c - Eigen::Vector2d(0, s), c + Eigen::Vector2d(0, s), colour, thickness);
}

void draw_x(core::Image& img, const Eigen::Vector2d& c, double s, Rgb colour, int thickness) {
  draw_line(img, c - Eigen::Vector2d(s, s), c + Eigen::Vector2d(s, s), colour, thickness);
  draw_line(img, c - Eigen::Vector2d(s, -s), c + Eigen::Vector2d(s, -s), colour, thickness);
}

void draw_line(core::Image& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness) {
  if (img.empty()) return;
  cv::Mat m = wrap(img);
  cv::line(m, fix(a), fix(b), colour_of(img, colour), thickness, cv::LINE_AA, kShift);
}

void draw_arrow(core::Image& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness) {
  if (img.empty()) return;
  cv::Mat m = wrap(img);
  const double len = (b - a).norm();
  cv::arrowedLine(m, fix(a), fix(b), colour_of(img, colour), thickness, cv::LINE_AA, kShift,
                  len > 0 ? std::min(0.3, 8.0 / len) : 0.1);
}

void draw_label(core::Image& img, const Eigen::Vector2d& at, const std::string& text, Rgb colour, double scale) {
  if (img.empty()) return;
  cv::Mat m = wrap(img);
  const cv::Point p(int(at.x()), int(at.y()));
  cv::putText(m, text, p, cv::FONT_HERSHEY_SIMPLEX, scale, colour_of(img, Rgb{0, 0, 0}), 3, cv::LINE_AA);
  cv::putText(m, text, p, cv::FONT_HERSHEY_SIMPLEX, scale, colour_of(img, colour), 1, cv::LINE_AA);
}

core::Image enlarge(const core::Image& img, int f) {
  core::Image out(img.width * f, img.height * f, img.channels);
  for (int r = 0; r < out.height; ++r)
    for (int c = 0; c < out.width; ++c) std::copy_n(img.at(c / f, r / f), img.channels, out.at(c, r));
  return out;
}

core::Image crop_image(const core::Image& img, int x0, int y0, int w, int h) {
  x0 = std::clamp(x0, 0, std::max(0, img.width - 1));
  y0 = std::clamp(y0, 0, std::max(0, img.height - 1));
  w = std::clamp(w, 1, img.width - x0);
  h = std::clamp(h, 1, img.height - y0);
  core::Image out(w, h, img.channels);
  for (int r = 0; r < h; ++r) std::copy_n(img.at(x0, y0 + r), std::size_t(w) * std::size_t(img.channels), out.at(0, r));
  return out;
}

}  // namespace telenano::vision
