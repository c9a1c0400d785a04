#include "app/vision/detect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace telenano::vision {

namespace {

constexpr std::array<const char*, 3> kNames = {"threshold", "components", "ellipse"};
constexpr double kPi = 3.14159265358979323846;

// The window [x0, x1) x [y0, y1) around a centre, clipped to the image.
struct Window {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

Window window_at(const core::Image& img, const Eigen::Vector2d& c, int half) {
  Window w;
  w.x0 = std::max(0, int(std::floor(c.x() - half)));
  w.y0 = std::max(0, int(std::floor(c.y() - half)));
  w.x1 = std::min(img.width, int(std::floor(c.x() + half)) + 1);
  w.y1 = std::min(img.height, int(std::floor(c.y() + half)) + 1);
  return w;
}

// Luminance of the window, 0..255, as float.
cv::Mat gray_window(const core::Image& img, const Window& w) {
  cv::Mat g(w.height(), w.width(), CV_32F);
  for (int r = 0; r < w.height(); ++r)
    for (int c = 0; c < w.width(); ++c) {
      const std::uint8_t* p = img.at(w.x0 + c, w.y0 + r);
      g.at<float>(r, c) =
          img.channels >= 3 ? float(0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]) : float(p[0]);
    }
  return g;
}

double median(std::vector<float> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Median and robust sigma (MAD) of the window's border.
void border_stats(const cv::Mat& g, double& bg, double& sigma) {
  std::vector<float> b;
  for (int c = 0; c < g.cols; ++c) b.push_back(g.at<float>(0, c)), b.push_back(g.at<float>(g.rows - 1, c));
  for (int r = 1; r + 1 < g.rows; ++r) b.push_back(g.at<float>(r, 0)), b.push_back(g.at<float>(r, g.cols - 1));
  bg = median(b);
  for (float& v : b) v = float(std::abs(v - bg));
  sigma = 1.4826 * median(b);
}

float bilinear(const cv::Mat& m, double x, double y) {
  // x, y in index coordinates (pixel centres at integers).
  const int c0 = int(std::floor(x)), r0 = int(std::floor(y));
  if (c0 < 0 || r0 < 0 || c0 + 1 >= m.cols || r0 + 1 >= m.rows) return -1.f;
  const float tx = float(x - c0), ty = float(y - r0);
  const float a = m.at<float>(r0, c0), b = m.at<float>(r0, c0 + 1), c = m.at<float>(r0 + 1, c0),
              d = m.at<float>(r0 + 1, c0 + 1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

Polarity polarity_at(const cv::Mat& g, const Eigen::Vector2d& click_local, double bg) {
  // Mean of a 5x5 around the click against the background.
  double s = 0;
  int n = 0;
  for (int dr = -2; dr <= 2; ++dr)
    for (int dc = -2; dc <= 2; ++dc) {
      const int r = int(std::floor(click_local.y())) + dr, c = int(std::floor(click_local.x())) + dc;
      if (r < 0 || c < 0 || r >= g.rows || c >= g.cols) continue;
      s += g.at<float>(r, c), ++n;
    }
  return n > 0 && s / n > bg ? Polarity::bright : Polarity::dark;
}

// ---- the thesis' threshold centroid ------------------------------------
Detection threshold_centroid(const core::Image& img, const Window& w, const Eigen::Vector2d& click,
                             const DetectOptions& o) {
  Detection d;
  const cv::Mat g = gray_window(img, w);
  double bg = 0, sigma = 0;
  border_stats(g, bg, sigma);
  Polarity pol = o.polarity;
  if (pol == Polarity::automatic) pol = polarity_at(g, click - Eigen::Vector2d(w.x0, w.y0), bg);
  double lo = 0, hi = 0;
  cv::minMaxLoc(g, &lo, &hi);
  const double extreme = pol == Polarity::dark ? lo : hi;
  const double tp = o.threshold >= 0 ? o.threshold : 0.5 * (bg + extreme);
  d.contrast = std::abs(extreme - bg) / 255.0;
  // Running mean over the pixels whose three channels pass T_p.
  double mx = 0, my = 0;
  int n = 0;
  for (int r = w.y0; r < w.y1; ++r)
    for (int c = w.x0; c < w.x1; ++c) {
      const std::uint8_t* p = img.at(c, r);
      bool pass = true;
      for (int k = 0; k < std::min(3, img.channels); ++k)
        pass = pass && (pol == Polarity::dark ? p[k] < tp : p[k] > tp);
      if (!pass) continue;
      mx = (n * mx + (c + 0.5)) / (n + 1);
      my = (n * my + (r + 0.5)) / (n + 1);
      ++n;
    }
  d.pixels = n;
  if (n == 0) {
    d.why = "no pixel in the window passes the threshold";
    return d;
  }
  d.found = true;
  d.center_px = Eigen::Vector2d(mx, my);
  d.radius_px = std::sqrt(n / kPi);
  return d;
}

// ---- the robust methods ------------------------------------------------
Detection robust(const core::Image& img, const Window& w, const Eigen::Vector2d& click, const DetectOptions& o) {
  Detection d;
  const cv::Mat g = gray_window(img, w);
  double bg = 0, sigma = 0;
  border_stats(g, bg, sigma);
  cv::Mat contrast = cv::abs(g - bg);
  double cmax = 0;
  cv::minMaxLoc(contrast, nullptr, &cmax);
  d.contrast = cmax / 255.0;
  if (!(cmax > 4 * sigma + 1.0)) {
    d.why = "no particle: the window has no contrast above its noise";
    return d;
  }
  cv::Mat c8;
  contrast.convertTo(c8, CV_8U, 255.0 / cmax);
  cv::Mat mask;
  const double level8 = cv::threshold(c8, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const double level = level8 * cmax / 255.0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const Eigen::Vector2d local = click - Eigen::Vector2d(w.x0, w.y0);
  int pick = 0;
  const int cr = int(std::floor(local.y())), cc = int(std::floor(local.x()));
  if (cr >= 0 && cc >= 0 && cr < labels.rows && cc < labels.cols) pick = labels.at<int>(cr, cc);
  if (pick == 0) {
    double best = 1e300;
    for (int k = 1; k < n; ++k) {
      if (stats.at<int>(k, cv::CC_STAT_AREA) < 4) continue;
      const double dx = centroids.at<double>(k, 0) + 0.5 - local.x(), dy = centroids.at<double>(k, 1) + 0.5 - local.y();
      if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, pick = k;
    }
  }
  if (pick == 0) {
    d.why = "no particle region near the click";
    return d;
  }
  // The component with its holes filled (a sphere's bright cap inside its dark rim).
  cv::Mat comp = labels == pick;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(comp.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat filled = cv::Mat::zeros(comp.size(), CV_8U);
  cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
  const cv::Moments mo = cv::moments(filled, true);
  if (!(mo.m00 > 0)) {
    d.why = "empty particle region";
    return d;
  }
  d.pixels = int(mo.m00);
  const double r_eq = std::sqrt(mo.m00 / kPi);
  Eigen::Vector2d center(mo.m10 / mo.m00 + 0.5, mo.m01 / mo.m00 + 0.5);  // continuous, window-local
  // Other components are masked out of the weights.
  cv::Mat others = (labels != pick) & (labels != 0);
  const double floor = 2.0 * sigma;
  const double rho = 1.3 * r_eq + 4.0;
  auto weighted_centroid = [&](Eigen::Vector2d e) {
    for (int it = 0; it < 60; ++it) {
      double sw = 0, sx = 0, sy = 0;
      const int r0 = std::max(0, int(std::floor(e.y() - rho))), r1 = std::min(contrast.rows - 1, int(std::ceil(e.y() + rho)));
      const int c0 = std::max(0, int(std::floor(e.x() - rho))), c1 = std::min(contrast.cols - 1, int(std::ceil(e.x() + rho)));
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) {
          const double x = c + 0.5, y = r + 0.5;
          if ((x - e.x()) * (x - e.x()) + (y - e.y()) * (y - e.y()) > rho * rho) continue;
          if (others.at<std::uint8_t>(r, c)) continue;
          const double wv = std::max(0.0, double(contrast.at<float>(r, c)) - floor);
          sw += wv, sx += wv * x, sy += wv * y;
        }
      if (!(sw > 0)) break;
      const Eigen::Vector2d next(sx / sw, sy / sw);
      const double moved = (next - e).norm();
      e = next;
      if (moved < 1e-4) break;
    }
    return e;
  };
  center = weighted_centroid(center);
  d.radius_px = r_eq;
  if (o.method == DetectMethod::ellipse) {
    // Edge points to a fraction of a pixel on 64 rays, then the ellipse.
    std::vector<cv::Point2f> edge;
    const double reach = 1.6 * r_eq + 4.0;
    for (int k = 0; k < 64; ++k) {
      const double a = 2 * kPi * k / 64, ux = std::cos(a), uy = std::sin(a);
      double prev = -1;
      for (double s = reach; s >= 0; s -= 0.1) {
        // index coordinates = continuous - 0.5
        const float v = bilinear(contrast, center.x() + s * ux - 0.5, center.y() + s * uy - 0.5);
        if (v < 0) {
          prev = -1;
          continue;
        }
        if (v >= level && prev >= 0 && prev < level) {
          const double t = (level - prev) / (v - prev);  // between s + 0.1 (prev) and s
          const double se = s + 0.1 * (1 - t);
          edge.emplace_back(float(center.x() + se * ux), float(center.y() + se * uy));
          break;
        }
        prev = v;
      }
    }
    if (edge.size() < 16) {
      d.why = "the particle's edge was not found on enough rays";
      return d;
    }
    const cv::RotatedRect e = cv::fitEllipse(edge);
    center = Eigen::Vector2d(e.center.x, e.center.y);
    d.radius_px = 0.25 * (e.size.width + e.size.height);
  }
  d.found = true;
  d.center_px = center + Eigen::Vector2d(w.x0, w.y0);
  return d;
}

}  // namespace

const char* detect_method_name(DetectMethod m) { return kNames[std::size_t(m)]; }

std::optional<DetectMethod> parse_detect_method(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return DetectMethod(i);
  return std::nullopt;
}

std::string detect_method_list() { return "threshold|components|ellipse"; }

Detection detect_particle(const core::Image& frame, const Eigen::Vector2d& click, const DetectOptions& o) {
  Detection d;
  if (frame.empty() || frame.channels < 1) {
    d.why = "empty frame";
    return d;
  }
  if (!click.allFinite() || click.x() < 0 || click.y() < 0 || click.x() >= frame.width || click.y() >= frame.height) {
    d.why = "the click lies outside the image";
    return d;
  }
  const int half = o.window_px > 0 ? o.window_px
                   : o.expected_radius_px > 0 ? std::max(6, int(std::ceil(2.5 * o.expected_radius_px)))
                                              : 24;
  Eigen::Vector2d at = click;
  const bool follow = o.recenter && o.method != DetectMethod::threshold;  // the thesis' window stays at the click
  for (int pass = 0; pass < (follow ? 4 : 1); ++pass) {
    const Window w = window_at(frame, at, half);
    if (w.width() < 5 || w.height() < 5) {
      d.found = false;
      d.why = "the window is too small";
      return d;
    }
    d = o.method == DetectMethod::threshold ? threshold_centroid(frame, w, at, o) : robust(frame, w, at, o);
    if (!d.found) return d;
    if ((d.center_px - at).norm() < 0.5) break;
    at = d.center_px;  // re-centre the window on the particle
  }
  return d;
}

std::vector<Detection> detect_all(const core::Image& frame, const DetectOptions& o) {
  std::vector<Detection> out;
  if (frame.empty() || frame.channels < 1 || frame.width < 5 || frame.height < 5) return out;
  const Window whole{0, 0, frame.width, frame.height};
  const cv::Mat g = gray_window(frame, whole);
  // The background and its noise over the whole frame (particles are few).
  std::vector<float> all(g.begin<float>(), g.end<float>());
  const double bg = median(all);
  for (float& v : all) v = float(std::abs(v - bg));
  const double sigma = std::max(1.4826 * median(all), 0.5);
  const cv::Mat mask = cv::abs(g - bg) > 6 * sigma + 1.0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const double r0 = o.expected_radius_px;
  const double r_lo = r0 > 0 ? 0.4 * r0 : 2.0, r_hi = r0 > 0 ? 2.5 * r0 : 60.0;
  DetectOptions each = o;
  if (each.method == DetectMethod::threshold) each.method = DetectMethod::components;
  for (int k = 1; k < n; ++k) {
    const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    if (x == 0 || y == 0 || x + w >= frame.width || y + h >= frame.height) continue;  // cut by the edge
    // The bounding box's size, not the area: a bright cap inside a dark rim
    // leaves the region a ring.
    const double r_box = 0.25 * (w + h);
    if (r_box < r_lo || r_box > r_hi) continue;
    const Eigen::Vector2d c(x + 0.5 * w, y + 0.5 * h);
    const Detection d = detect_particle(frame, c, each);
    if (!d.found) continue;
    bool duplicate = false;
    for (const Detection& e : out) duplicate = duplicate || (e.center_px - d.center_px).norm() < std::max(e.radius_px, 2.0);
    if (!duplicate) out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const Detection& a, const Detection& b) {
    return a.center_px.y() != b.center_px.y() ? a.center_px.y() < b.center_px.y() : a.center_px.x() < b.center_px.x();
  });
  return out;
}

}  // namespace telenano::vision
