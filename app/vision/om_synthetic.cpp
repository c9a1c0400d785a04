#include "app/vision/om_synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "physics/core/error.hpp"

namespace telenano::vision {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Reflectances (linear, RGB) under the microscope's white illumination.
const cv::Vec3f kSilicon(0.56f, 0.58f, 0.63f);
const cv::Vec3f kGold(0.95f, 0.74f, 0.33f);
const cv::Vec3f kCantilever(0.065f, 0.066f, 0.075f);
constexpr float kScatter = 0.07f;  // what a steep slope still sends back (diffuse)

// Share of the specular reflection of a facet tilted by `slope_rad` that
// enters an objective of numerical aperture `na`: the reflected ray leaves
// at twice the tilt, accepted up to asin(na); a soft edge of ±20 %.
float acceptance(double slope_rad, double na) {
  const double limit = 0.5 * std::asin(std::clamp(na, 0.05, 0.95));
  const double t = std::clamp((slope_rad - 0.8 * limit) / (0.4 * limit), 0.0, 1.0);
  const double smooth = t * t * (3 - 2 * t);
  return float(kScatter + (1.0 - kScatter) * (1.0 - smooth));
}

// The map's heights on the fine grid (sample coordinates of pixel centres),
// bilinear, NaN outside the map.
cv::Mat heights_on_grid(const core::HeightMap& map, int w, int h, double x0, double y0, double pitch) {
  cv::Mat z(h, w, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  if (map.xres < 2 || map.yres < 2) return z;
  // Average the map down first where it is finer than the grid.
  const double dx = map.dx_m();
  cv::Mat m(map.yres, map.xres, CV_64F, const_cast<double*>(map.data.data()));
  cv::Mat mf;
  m.convertTo(mf, CV_32F);
  cv::patchNaNs(mf, 0.0);
  if (dx < pitch) {
    const int nx = std::max(2, int(std::lround(map.xreal_m / pitch))), ny = std::max(2, int(std::lround(map.yreal_m / pitch)));
    cv::resize(mf, mf, cv::Size(nx, ny), 0, 0, cv::INTER_AREA);
  }
  const double sx = map.xreal_m / mf.cols, sy = map.yreal_m / mf.rows;
  for (int r = 0; r < h; ++r) {
    float* row = z.ptr<float>(r);
    const double fy = (y0 + (r + 0.5) * pitch - map.yoff_m) / sy - 0.5;
    if (fy < -0.5 || fy > mf.rows - 0.5) continue;
    const int r0 = std::clamp(int(std::floor(fy)), 0, mf.rows - 1), r1 = std::min(r0 + 1, mf.rows - 1);
    const float ty = float(std::clamp(fy - r0, 0.0, 1.0));
    for (int c = 0; c < w; ++c) {
      const double fx = (x0 + (c + 0.5) * pitch - map.xoff_m) / sx - 0.5;
      if (fx < -0.5 || fx > mf.cols - 0.5) continue;
      const int c0 = std::clamp(int(std::floor(fx)), 0, mf.cols - 1), c1 = std::min(c0 + 1, mf.cols - 1);
      const float tx = float(std::clamp(fx - c0, 0.0, 1.0));
      const float top = mf.at<float>(r0, c0) * (1 - tx) + mf.at<float>(r0, c1) * tx;
      const float bottom = mf.at<float>(r1, c0) * (1 - tx) + mf.at<float>(r1, c1) * tx;
      row[c] = top * (1 - ty) + bottom * ty;
    }
  }
  return z;
}

// The sample point at the frame's top-left corner.
Eigen::Vector2d frame_origin_m(const core::HeightMap& map, const OmOptions& o) {
  const Eigen::Vector2d center =
      o.center_m.value_or(Eigen::Vector2d(map.xoff_m + 0.5 * map.xreal_m, map.yoff_m + 0.5 * map.yreal_m));
  return center - 0.5 * o.m_per_px * Eigen::Vector2d(o.width, o.height);
}

}  // namespace

Eigen::Vector2d om_pixel_of(const core::HeightMap& map, const OmOptions& o, const Eigen::Vector2d& sample_m) {
  return (sample_m - frame_origin_m(map, o)) / o.m_per_px;
}

core::Image synthesize_om_image(const core::HeightMap& map, const std::vector<core::ParticleState>& particles,
                                  const OmOptions& o) {
  if (o.width < 8 || o.height < 8 || o.width > 8192 || o.height > 8192 || !(o.m_per_px > 0) || o.supersampling < 1 ||
      o.supersampling > 8)
    throw InputError("OM image: size, pixel pitch or supersampling out of range");
  const int ss = o.supersampling;
  const int w = o.width * ss, h = o.height * ss;
  const double pitch = o.m_per_px / ss;
  const Eigen::Vector2d center =
      o.center_m.value_or(Eigen::Vector2d(map.xoff_m + 0.5 * map.xreal_m, map.yoff_m + 0.5 * map.yreal_m));
  const Eigen::Vector2d origin = frame_origin_m(map, o);
  const double x0 = origin.x(), y0 = origin.y();

  // Reflected light from the substrate: grey Si, dark where steep.
  const cv::Mat z = heights_on_grid(map, w, h, x0, y0, pitch);
  cv::Mat light(h, w, CV_32FC3, cv::Scalar(kSilicon[0], kSilicon[1], kSilicon[2]));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float zc = z.at<float>(r, c);
      if (std::isnan(zc)) continue;
      const auto at = [&](int rr, int cc) {
        const float v = z.at<float>(std::clamp(rr, 0, h - 1), std::clamp(cc, 0, w - 1));
        return std::isnan(v) ? zc : v;
      };
      const double gx = (at(r, c + 1) - at(r, c - 1)) / (2 * pitch), gy = (at(r + 1, c) - at(r - 1, c)) / (2 * pitch);
      light.at<cv::Vec3f>(r, c) = kSilicon * acceptance(std::atan(std::hypot(gx, gy)), o.numerical_aperture);
    }
  // Gold-coated spheres: the slope of a sphere at distance d from its axis
  // is asin(d/r), so a bright cap with a dark rim.
  for (const auto& p : particles) {
    const double cx = (p.center_m.x() - x0) / pitch, cy = (p.center_m.y() - y0) / pitch, rp = p.radius_m / pitch;
    for (int r = std::max(0, int(cy - rp) - 1); r <= std::min(h - 1, int(cy + rp) + 1); ++r)
      for (int c = std::max(0, int(cx - rp) - 1); c <= std::min(w - 1, int(cx + rp) + 1); ++c) {
        const double d = std::hypot(c + 0.5 - cx, r + 0.5 - cy);
        if (d >= rp) continue;
        light.at<cv::Vec3f>(r, c) = kGold * acceptance(std::asin(d / rp), o.numerical_aperture);
      }
  }
  // Diffraction-limited blur: Gaussian of the given FWHM.
  const double sigma_px = o.resolution_m / (2 * std::sqrt(2 * std::log(2.0))) / pitch;
  cv::GaussianBlur(light, light, cv::Size(0, 0), sigma_px);

  // The cantilever: a beam from the tip towards the image top (rotated by
  // the angle), pointed at its free end, out of focus.
  if (o.cantilever) {
    const Eigen::Vector2d tip = o.tip_m.value_or(Eigen::Vector2d(map.xoff_m + 0.5 * map.xreal_m, map.yoff_m));
    double a = 0;
    if (o.cantilever_angle_deg) {
      a = *o.cantilever_angle_deg * kPi / 180;
    } else if ((tip - center).norm() > 1e-3 * o.width * o.m_per_px) {
      a = std::atan2(tip.x() - center.x(), -(tip.y() - center.y()));  // along = (sin a, -cos a)
    }
    const Eigen::Vector2d along(std::sin(a), -std::cos(a)), side(std::cos(a), std::sin(a));
    const double half = 0.5 * o.cantilever_width_m;
    const Eigen::Vector2d point = tip - along * o.cantilever_setback_m;
    const Eigen::Vector2d far = point + along * (o.width + o.height) * o.m_per_px * 2;
    const double shoulder = half / std::tan(o.cantilever_point_deg * kPi / 180);
    const Eigen::Vector2d corners[5] = {point, point + along * shoulder + side * half, far + side * half,
                                        far - side * half, point + along * shoulder - side * half};
    std::vector<cv::Point> poly;
    for (const auto& q : corners) poly.emplace_back(int(std::lround((q.x() - x0) / pitch)), int(std::lround((q.y() - y0) / pitch)));
    cv::Mat mask(h, w, CV_32F, cv::Scalar(0));
    cv::fillConvexPoly(mask, poly, cv::Scalar(1.0), cv::LINE_AA);
    cv::GaussianBlur(mask, mask, cv::Size(0, 0), 1.0e-6 / pitch);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const float m = mask.at<float>(r, c);
        cv::Vec3f& v = light.at<cv::Vec3f>(r, c);
        v = v * (1 - m) + kCantilever * m;
      }
  }
  // To camera pixels, with vignetting, noise and the sRGB-like gamma of a camera.
  cv::Mat small;
  cv::resize(light, small, cv::Size(o.width, o.height), 0, 0, cv::INTER_AREA);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<float> noise(0.f, float(o.noise));
  core::Image out(o.width, o.height, 3);
  const double rmax2 = 0.25 * (double(o.width) * o.width + double(o.height) * o.height);
  for (int r = 0; r < o.height; ++r)
    for (int c = 0; c < o.width; ++c) {
      const double dx = c + 0.5 - 0.5 * o.width, dy = r + 0.5 - 0.5 * o.height;
      const float vignette = float(1.0 - 0.22 * (dx * dx + dy * dy) / rmax2);
      const cv::Vec3f v = small.at<cv::Vec3f>(r, c) * vignette;
      for (int k = 0; k < 3; ++k) {
        const float g = std::pow(std::clamp(v[k], 0.f, 1.f), 1.f / 2.2f) + noise(rng);
        out.at(c, r)[k] = std::uint8_t(std::lround(std::clamp(g, 0.f, 1.f) * 255.f));
      }
    }
  return out;
}

}  // namespace telenano::vision
