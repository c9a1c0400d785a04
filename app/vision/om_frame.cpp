#include "app/vision/om_frame.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::vision {

Eigen::Matrix2d OmFrame::linear() const {
  const double m = mirrored ? -1.0 : 1.0;
  Eigen::Matrix2d l;
  l << m * std::cos(phi_rad), -m * std::sin(gamma_rad), std::sin(phi_rad), std::cos(gamma_rad);
  return scale_m_per_px * l;
}

Eigen::Vector2d OmFrame::to_world(const Eigen::Vector2d& pixel) const { return linear() * pixel + offset_m; }

Eigen::Vector2d OmFrame::pixel_delta(const Eigen::Vector2d& world_delta_m) const {
  return linear().inverse() * world_delta_m;
}

Eigen::Vector2d OmFrame::to_pixel(const Eigen::Vector2d& world_m) const { return pixel_delta(world_m - offset_m); }

Eigen::Matrix3d OmFrame::eq_7_14_matrix(double image_width_px) const {
  const Eigen::Matrix2d l = linear();
  const Eigen::Vector2d t = -l * Eigen::Vector2d(image_width_px, 0);
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a.topLeftCorner<2, 2>() = l;
  a.topRightCorner<2, 1>() = t;
  return a;
}

FrameCalibration calibrate_om_frame(std::span<const FrameObservation> obs) {
  const std::size_t n = obs.size();
  if (n < 3) throw InputError("OM frame calibration: at least 3 observations are needed, got " + std::to_string(n));
  for (const auto& o : obs)
    if (!o.stage_m.allFinite() || !o.pixel.allFinite())
      throw InputError("OM frame calibration: an observation is not finite");

  // Centre the pixels for conditioning; the offset is moved back at the end.
  Eigen::Vector2d mean_px = Eigen::Vector2d::Zero(), mean_w = Eigen::Vector2d::Zero();
  for (const auto& o : obs) mean_px += o.pixel, mean_w += o.stage_m;
  mean_px /= double(n), mean_w /= double(n);

  // 1. The unconstrained affine fit w - w_mean = B (p - p_mean).
  Eigen::Matrix2d pp = Eigen::Matrix2d::Zero(), wp = Eigen::Matrix2d::Zero();
  for (const auto& o : obs) {
    const Eigen::Vector2d p = o.pixel - mean_px, w = o.stage_m - mean_w;
    pp += p * p.transpose();
    wp += w * p.transpose();
  }
  if (std::abs(pp.determinant()) < 1e-9 * pp.squaredNorm())
    throw InputError("OM frame calibration: the particle positions are collinear (the scan must span two directions)");
  const Eigen::Matrix2d b = wp * pp.inverse();
  const bool mirrored = b.determinant() < 0;
  const double m = mirrored ? -1.0 : 1.0;
  Eigen::Matrix2d d = b;
  d.row(0) *= m;  // = s [cos phi, -sin gamma; sin phi, cos gamma]
  FrameCalibration out;
  out.affine_scale_x_m_per_px = d.col(0).norm();
  out.affine_scale_y_m_per_px = d.col(1).norm();
  const double s0 = 0.5 * (out.affine_scale_x_m_per_px + out.affine_scale_y_m_per_px);
  if (!(s0 > 0)) throw InputError("OM frame calibration: the stage did not move");

  // 2. Gauss-Newton on (s/s0, phi, gamma, t/s0) with the residual in pixels
  //    of s0 (the model of Eq. 7.14 with a free offset).
  Eigen::Matrix<double, 5, 1> x;
  x << 1.0, std::atan2(d(1, 0), d(0, 0)), std::atan2(-d(0, 1), d(1, 1)), 0.0, 0.0;
  Eigen::Matrix<double, 5, 5> normal = Eigen::Matrix<double, 5, 5>::Identity();
  double ssr = 0;
  for (int it = 0; it < 50; ++it) {
    normal.setZero();
    Eigen::Matrix<double, 5, 1> g = Eigen::Matrix<double, 5, 1>::Zero();
    ssr = 0;
    const double s = x(0), cp = std::cos(x(1)), sp = std::sin(x(1)), cg = std::cos(x(2)), sg = std::sin(x(2));
    for (const auto& o : obs) {
      const Eigen::Vector2d p = o.pixel - mean_px, w = (o.stage_m - mean_w) / s0;
      const double u = p.x(), v = p.y();
      const Eigen::Vector2d f(m * s * (cp * u - sg * v) + x(3), s * (sp * u + cg * v) + x(4));
      const Eigen::Vector2d r = w - f;
      Eigen::Matrix<double, 2, 5> j;
      j << m * (cp * u - sg * v), -m * s * sp * u, -m * s * cg * v, 1, 0,  //
          sp * u + cg * v, s * cp * u, -s * sg * v, 0, 1;
      normal += j.transpose() * j;
      g += j.transpose() * r;
      ssr += r.squaredNorm();
    }
    const Eigen::Matrix<double, 5, 1> step = normal.ldlt().solve(g);
    x += step;
    out.iterations = it + 1;
    if (step.norm() < 1e-13) break;
  }

  out.frame.scale_m_per_px = x(0) * s0;
  out.frame.phi_rad = std::remainder(x(1), 2 * 3.14159265358979323846);
  out.frame.gamma_rad = std::remainder(x(2), 2 * 3.14159265358979323846);
  out.frame.mirrored = mirrored;
  // Offset: w = L (p - p_mean) + w_mean + t s0  =>  w = L p + (w_mean + t s0 - L p_mean).
  out.frame.offset_m = mean_w + s0 * Eigen::Vector2d(x(3), x(4)) - out.frame.linear() * mean_px;

  // Residuals at the solution.
  double sum2 = 0;
  for (const auto& o : obs) {
    const double r = (o.stage_m - out.frame.to_world(o.pixel)).norm();
    out.residuals_m.push_back(r);
    sum2 += r * r;
    out.max_residual_m = std::max(out.max_residual_m, r);
  }
  out.rms_residual_m = std::sqrt(sum2 / double(n));
  out.rms_residual_px = out.rms_residual_m / out.frame.scale_m_per_px;
  if (2 * n > 5) {
    const double sigma2 = ssr / double(2 * n - 5);
    const Eigen::Matrix<double, 5, 5> cov = sigma2 * normal.inverse();
    out.scale_stderr_m_per_px = std::sqrt(std::max(0.0, cov(0, 0))) * s0;
    out.phi_stderr_rad = std::sqrt(std::max(0.0, cov(1, 1)));
    out.gamma_stderr_rad = std::sqrt(std::max(0.0, cov(2, 2)));
  }
  return out;
}

std::vector<Eigen::Vector2d> calibration_scan_positions(const Eigen::Vector2d& center_m, double step_m, int n) {
  if (n < 2 || n > 100 || !(step_m > 0)) throw InputError("calibration scan: need 2-100 points per axis and a step > 0");
  std::vector<Eigen::Vector2d> out;
  const double half = 0.5 * (n - 1) * step_m;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) out.push_back(center_m + Eigen::Vector2d(c * step_m - half, r * step_m - half));
  return out;
}

}  // namespace telenano::vision
