#include "app/vision/om_camera.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"

namespace telenano::vision {

using Eigen::Vector2d;

Vector2d OmCamera::pixel_of(const Vector2d& q, const Vector2d& tip) const { return frame.to_pixel(q - tip); }
Vector2d OmCamera::sample_of(const Vector2d& p, const Vector2d& tip) const { return frame.to_world(p) + tip; }

OmCamera thesis_camera(double phi_deg, double gamma_deg, const Vector2d& tip_px) {
  OmCamera c;
  c.frame.scale_m_per_px = 95e-9;
  c.frame.phi_rad = phi_deg * 3.14159265358979323846 / 180;
  c.frame.gamma_rad = gamma_deg * 3.14159265358979323846 / 180;
  c.frame.mirrored = true;
  c.frame.offset_m = Vector2d::Zero();
  c.frame.offset_m = -c.frame.to_world(tip_px);  // the tip (lab origin) at tip_px
  return c;
}

core::Image render_om_frame(const OmCamera& cam, const Vector2d& tip, const std::vector<core::ParticleState>& particles,
                              const std::optional<Roi>& roi_in, std::uint64_t seed) {
  const Roi roi = roi_in.value_or(Roi{0, 0, cam.width, cam.height});
  if (roi.width < 1 || roi.height < 1 || roi.width > 8192 || roi.height > 8192)
    throw InputError("OM camera: region out of range");
  const double s = cam.frame.scale_m_per_px;
  // The region's footprint on the sample, and an axis-aligned render of it.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (double cx : {double(roi.x0), double(roi.x0 + roi.width)})
    for (double cy : {double(roi.y0), double(roi.y0 + roi.height)}) {
      const Vector2d q = cam.sample_of(Vector2d(cx, cy), tip);
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
  OmOptions o;
  o.m_per_px = s;
  o.resolution_m = cam.resolution_m;
  o.noise = 0;  // added after the warp
  o.supersampling = cam.supersampling;
  o.width = int(std::ceil((hi.x() - lo.x()) / s)) + 8;
  o.height = int(std::ceil((hi.y() - lo.y()) / s)) + 8;
  o.center_m = 0.5 * (lo + hi);
  o.tip_m = tip;
  o.cantilever = cam.cantilever;
  o.cantilever_angle_deg = cam.cantilever_angle_deg;
  const core::Image big = synthesize_om_image(core::HeightMap{}, particles, o);
  const Vector2d big0 = *o.center_m - 0.5 * s * Vector2d(o.width, o.height);  // sample point of its corner

  // Camera index (i, j) -> continuous camera pixel p = roi0 + (i, j) + 0.5
  // -> sample q = L p + offset + tip -> source index (q - big0)/s - 0.5.
  const Eigen::Matrix2d a = cam.frame.linear() / s;
  const Vector2d b = a * Vector2d(roi.x0 + 0.5, roi.y0 + 0.5) + (cam.frame.offset_m + tip - big0) / s -
                     Vector2d(0.5, 0.5);
  const cv::Mat m = (cv::Mat_<double>(2, 3) << a(0, 0), a(0, 1), b.x(), a(1, 0), a(1, 1), b.y());
  cv::Mat src(big.height, big.width, CV_8UC3, const_cast<std::uint8_t*>(big.pixels.data()));
  cv::Mat dst;
  cv::warpAffine(src, dst, m, cv::Size(roi.width, roi.height), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  core::Image out(roi.width, roi.height, 3);
  std::mt19937_64 rng(seed ^ cam.seed);
  std::normal_distribution<double> noise(0.0, cam.noise * 255.0);
  for (int r = 0; r < roi.height; ++r)
    for (int c = 0; c < roi.width; ++c) {
      const cv::Vec3b v = dst.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) {
        const double g = double(v[k]) + (cam.noise > 0 ? noise(rng) : 0.0);
        out.at(c, r)[k] = std::uint8_t(std::clamp(std::lround(g), 0L, 255L));
      }
    }
  return out;
}

}  // namespace telenano::vision
