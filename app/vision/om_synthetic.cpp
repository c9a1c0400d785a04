#include "app/vision/om_synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "app/vision/blur_bin.hpp"
#include "physics/core/error.hpp"

namespace telenano::vision {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Reflectances (linear, RGB) under the microscope's white illumination.
const cv::Vec3f kSilicon(0.56f, 0.58f, 0.63f);
const cv::Vec3f kGold(0.95f, 0.74f, 0.33f);
const cv::Vec3f kCantilever(0.065f, 0.066f, 0.075f);
constexpr float kScatter = 0.07f;  // what a steep slope still sends back (diffuse)
// The out-of-focus cantilever's edge: a Gaussian of this σ (several µm above
// the focal plane, Fig. 3.6).
constexpr double kCantileverBlur_m = 1.0e-6;

// Share of the specular reflection of a facet tilted by `slope_rad` that
// enters an objective of numerical aperture `na`: the reflected ray leaves
// at twice the tilt, accepted up to asin(na); a soft edge of ±20 %.
float acceptance(double slope_rad, double na) {
  const double limit = 0.5 * std::asin(std::clamp(na, 0.05, 0.95));
  const double t = std::clamp((slope_rad - 0.8 * limit) / (0.4 * limit), 0.0, 1.0);
  const double smooth = t * t * (3 - 2 * t);
  return float(kScatter + (1.0 - kScatter) * (1.0 - smooth));
}

// acceptance() of a facet of gradient (gx, gy): flat and steep facets (the
// most) skip the trigonometry; the values are acceptance()'s.
class SlopeAcceptance {
 public:
  explicit SlopeAcceptance(double na) : na_(na) {
    const double limit = 0.5 * std::asin(std::clamp(na, 0.05, 0.95));
    flat_below2_ = std::pow(std::tan(0.8 * limit), 2) * (1 - 1e-9);
    steep_above2_ = std::pow(std::tan(1.2 * limit), 2) * (1 + 1e-9);
    flat_ = acceptance(0, na);
    steep_ = acceptance(0.5 * kPi, na);
  }
  float operator()(double gx, double gy) const {
    const double g2 = gx * gx + gy * gy;
    if (g2 < flat_below2_) return flat_;
    if (g2 > steep_above2_) return steep_;
    return acceptance(std::atan(std::hypot(gx, gy)), na_);
  }

 private:
  double na_, flat_below2_, steep_above2_;
  float flat_, steep_;
};

// The reflected light on the fine grid (w x h pixels of `pitch`, origin
// x0, y0), a row at a time: the image is never held whole (blur_and_bin
// asks for the rows its window needs; docs/visulator.md, snapshot).
class LightRows {
 public:
  LightRows(const core::HeightMap& map, const std::vector<core::ParticleState>& particles, const OmOptions& o, int w,
            int h, double x0, double y0, double pitch)
      : map_(map), particles_(particles), accepted_(o.numerical_aperture), na_(o.numerical_aperture), w_(w), h_(h),
        x0_(x0), y0_(y0), pitch_(pitch), z_(kZRows * std::size_t(w)) {
    if (map.xres < 2 || map.yres < 2) return;
    // Average the map down first where it is finer than the grid.
    cv::Mat m(map.yres, map.xres, CV_64F, const_cast<double*>(map.data.data()));
    m.convertTo(mf_, CV_32F);
    cv::patchNaNs(mf_, 0.0);
    if (map.dx_m() < pitch) {
      const int nx = std::max(2, int(std::lround(map.xreal_m / pitch))),
                ny = std::max(2, int(std::lround(map.yreal_m / pitch)));
      cv::resize(mf_, mf_, cv::Size(nx, ny), 0, 0, cv::INTER_AREA);
    }
  }

  // Row r (w x 3 floats) into `out`: grey Si, dark where steep, and the
  // gold-coated spheres (the slope of a sphere at distance d from its axis
  // is asin(d/r), so a bright cap with a dark rim).
  const float* row(int r, float* out) {
    const float* z = z_row(r);
    const float* up = z_row(std::max(r - 1, 0));
    const float* down = z_row(std::min(r + 1, h_ - 1));  // the ring holds all three
    for (int c = 0; c < w_; ++c) {
      cv::Vec3f v = kSilicon;
      const float zc = z[c];
      if (!std::isnan(zc)) {
        const auto or_here = [&](float q) { return std::isnan(q) ? zc : q; };
        const float left = or_here(z[std::max(c - 1, 0)]), right = or_here(z[std::min(c + 1, w_ - 1)]);
        const double gx = (right - left) / (2 * pitch_), gy = (or_here(down[c]) - or_here(up[c])) / (2 * pitch_);
        v = kSilicon * accepted_(gx, gy);
      }
      for (int k = 0; k < 3; ++k) out[3 * c + k] = v[k];
    }
    for (const auto& p : particles_) {
      const double cx = (p.center_m.x() - x0_) / pitch_, cy = (p.center_m.y() - y0_) / pitch_, rp = p.radius_m / pitch_;
      if (r < int(cy - rp) - 1 || r > int(cy + rp) + 1) continue;
      for (int c = std::max(0, int(cx - rp) - 1); c <= std::min(w_ - 1, int(cx + rp) + 1); ++c) {
        const double d = std::hypot(c + 0.5 - cx, r + 0.5 - cy);
        if (d >= rp) continue;
        const cv::Vec3f v = kGold * acceptance(std::asin(d / rp), na_);
        for (int k = 0; k < 3; ++k) out[3 * c + k] = v[k];
      }
    }
    return out;
  }

 private:
  static constexpr std::size_t kZRows = 4;  // rows r - 1, r, r + 1 and one to spare
  const core::HeightMap& map_;
  const std::vector<core::ParticleState>& particles_;
  SlopeAcceptance accepted_;
  double na_;
  int w_, h_;
  double x0_, y0_, pitch_;
  cv::Mat mf_;  // the map as floats (averaged down where finer than the grid)
  std::vector<float> z_;
  int z_held_[kZRows] = {-1, -1, -1, -1};

  // The map's heights along fine row r (sample coordinates of pixel
  // centres), bilinear, NaN outside the map; kept in a ring of four rows.
  const float* z_row(int r) {
    const std::size_t slot = std::size_t(r) % kZRows;
    float* row = z_.data() + slot * std::size_t(w_);
    if (z_held_[slot] == r) return row;
    z_held_[slot] = r;
    std::fill(row, row + w_, std::numeric_limits<float>::quiet_NaN());
    if (mf_.empty()) return row;
    const double sx = map_.xreal_m / mf_.cols, sy = map_.yreal_m / mf_.rows;
    const double fy = (y0_ + (r + 0.5) * pitch_ - map_.yoff_m) / sy - 0.5;
    if (fy < -0.5 || fy > mf_.rows - 0.5) return row;
    const int r0 = std::clamp(int(std::floor(fy)), 0, mf_.rows - 1), r1 = std::min(r0 + 1, mf_.rows - 1);
    const float ty = float(std::clamp(fy - r0, 0.0, 1.0));
    for (int c = 0; c < w_; ++c) {
      const double fx = (x0_ + (c + 0.5) * pitch_ - map_.xoff_m) / sx - 0.5;
      if (fx < -0.5 || fx > mf_.cols - 0.5) continue;
      const int c0 = std::clamp(int(std::floor(fx)), 0, mf_.cols - 1), c1 = std::min(c0 + 1, mf_.cols - 1);
      const float tx = float(std::clamp(fx - c0, 0.0, 1.0));
      const float top = mf_.at<float>(r0, c0) * (1 - tx) + mf_.at<float>(r0, c1) * tx;
      const float bottom = mf_.at<float>(r1, c0) * (1 - tx) + mf_.at<float>(r1, c1) * tx;
      row[c] = top * (1 - ty) + bottom * ty;
    }
    return row;
  }
};

// The cantilever's out-of-focus silhouette on the camera's grid (w x h
// pixels): the polygon's coverage blurred by a Gaussian of `blur_m`. Its
// corners are given in fine pixels (`ss` to a camera pixel, pitch
// `fine_pitch`, origin x0, y0), placed to 1/16 of a camera pixel. The blur
// (1 µm, ~10 camera pixels) makes the mask smooth over many camera pixels,
// so it is computed at the camera's pitch, not the fine one (1/ss² of
// the cost; docs/visulator.md, snapshot).
cv::Mat silhouette(const Eigen::Vector2d (&corners)[5], int w, int h, double x0, double y0, double fine_pitch,
                   int ss, double blur_m) {
  constexpr int kShift = 4;  // fractional bits of the vertices
  std::vector<cv::Point> poly;
  for (const auto& q : corners) {
    // A fine pixel centre u (as the fine grid rounds it) is the camera (u + 0.5) / ss - 0.5.
    const auto camera = [&](double u) { return int(std::lround(((u + 0.5) / ss - 0.5) * (1 << kShift))); };
    poly.emplace_back(camera((q.x() - x0) / fine_pitch), camera((q.y() - y0) / fine_pitch));
  }
  cv::Mat mask(h, w, CV_32F, cv::Scalar(0));
  cv::fillConvexPoly(mask, poly, cv::Scalar(1.0), cv::LINE_AA, kShift);
  cv::GaussianBlur(mask, mask, cv::Size(0, 0), blur_m / (fine_pitch * ss));
  return mask;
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

  // The reflected light on the fine grid, blurred by the diffraction-limited
  // PSF (a Gaussian of the given FWHM) and averaged down to camera pixels,
  // in one pass over rows made as the blur needs them (blur_bin.hpp).
  LightRows light(map, particles, o, w, h, x0, y0, pitch);
  const double sigma_px = o.resolution_m / (2 * std::sqrt(2 * std::log(2.0))) / pitch;
  cv::Mat small =
      blur_and_bin(w, h, [&](int r, float* scratch) { return light.row(r, scratch); }, sigma_px, ss);

  // The cantilever: a beam from the tip towards the image top (rotated by
  // the angle), pointed at its free end, out of focus. Laid over the camera
  // pixels (the mask varies little across the ss x ss fine pixels of one).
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
    const cv::Mat mask = silhouette(corners, o.width, o.height, x0, y0, pitch, ss, kCantileverBlur_m);
    for (int r = 0; r < o.height; ++r)
      for (int c = 0; c < o.width; ++c) {
        const float m = mask.at<float>(r, c);
        cv::Vec3f& v = small.at<cv::Vec3f>(r, c);
        v = v * (1 - m) + kCantilever * m;
      }
  }
  // Vignetting, noise and the sRGB-like gamma of a camera.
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
