#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace telenano::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
}  // namespace

void OrbitCamera::rotate(double d_az, double d_el) {
  azimuth_deg = std::remainder(azimuth_deg + d_az, 360.0);
  elevation_deg = std::clamp(elevation_deg + d_el, kMinElevationDeg, kMaxElevationDeg);
}

void OrbitCamera::zoom_by(double factor) {
  if (factor > 0 && std::isfinite(factor)) zoom = std::clamp(zoom * factor, kMinZoom, kMaxZoom);
}

OrbitCamera OrbitCamera::bounded() const {
  const OrbitCamera d;
  const auto finite_or = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
  OrbitCamera c = *this;
  c.azimuth_deg = finite_or(azimuth_deg, d.azimuth_deg);
  // Beyond a turn, the same direction within one (1e308 degrees would overflow in radians).
  if (std::abs(c.azimuth_deg) > kMaxAbsAzimuthDeg) c.azimuth_deg = std::remainder(c.azimuth_deg, 360.0);
  c.elevation_deg = std::clamp(finite_or(elevation_deg, d.elevation_deg), kMinElevationDeg, kMaxElevationDeg);
  c.zoom = std::clamp(finite_or(zoom, d.zoom), kMinZoom, kMaxZoom);
  c.fov_y_deg = std::clamp(finite_or(fov_y_deg, d.fov_y_deg), 1.0, 170.0);
  if (!pan.allFinite()) c.pan = d.pan;
  return c;
}

void OrbitCamera::pan_pixels(double dx_px, double dy_px, const CameraFrame& f) {
  // World units per pixel at the target's distance.
  const double per_px = 1.0 / f.pixels(1.0, (f.eye - f.target).norm());
  const Eigen::Vector3d right(f.view(0, 0), f.view(0, 1), f.view(0, 2));
  const Eigen::Vector3d up(f.view(1, 0), f.view(1, 1), f.view(1, 2));
  pan += (-dx_px * right + dy_px * up) * per_px;
}

void OrbitCamera::reset() { *this = OrbitCamera{}; }

Eigen::Matrix4f look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Eigen::Matrix4f perspective(double fov_y, double aspect, double near, double far) {
  const double t = 1.0 / std::tan(fov_y / 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2 * far * near / (near - far);
  m(3, 2) = -1;
  return m.cast<float>();
}

Eigen::Matrix4f orthographic(double l, double r, double b, double t, double n, double f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  return m.cast<float>();
}

CameraFrame camera_frame(const OrbitCamera& camera, const Eigen::Vector3d& orbit_center,
                         const std::vector<Eigen::Vector3d>& content, int w, int h) {
  const OrbitCamera cam = camera.bounded();
  CameraFrame f;
  const double aspect = double(std::max(w, 1)) / double(std::max(h, 1));
  const double fov_y = rad(cam.fov_y_deg);
  const double tan_y = std::tan(fov_y / 2), tan_x = tan_y * aspect;
  const double az = rad(cam.azimuth_deg), el = rad(cam.elevation_deg);
  const Eigen::Vector3d dir(std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el));
  // The horizontal "right" of the orbit keeps the up vector defined at 90°.
  const Eigen::Vector3d right(std::cos(az), std::sin(az), 0.0);
  const Eigen::Vector3d up = right.cross(-dir).normalized();
  constexpr double kFill = 0.94;  // share of the viewport the content may fill
  // Centre the content's projection, then find the distance at which every
  // point is inside the field of view; twice, since centring depends on
  // the distance under perspective.
  Eigen::Vector3d center = orbit_center;
  double distance = 1.0, half_h = 1e-6;
  double radius = 1e-6;
  for (const auto& p : content) radius = std::max(radius, (p - orbit_center).norm());
  distance = radius / std::min(tan_x, tan_y);
  for (int pass = 0; pass < 3; ++pass) {
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const auto& p : content) {
      const Eigen::Vector3d c = p - center;
      const double depth = cam.orthographic ? 1.0 : std::max(distance - c.dot(dir), 1e-9);
      const double x = c.dot(right) / depth, y = c.dot(up) / depth;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    // Shift the centre by the offset of the projected box (in the view plane at the centre's depth).
    const double scale = cam.orthographic ? 1.0 : distance;
    center += right * (0.5 * (lo_x + hi_x) * scale) + up * (0.5 * (lo_y + hi_y) * scale);
    // The distance (or orthographic half height) that fits the extents.
    double need = 1e-9, need_h = 1e-9;
    for (const auto& p : content) {
      const Eigen::Vector3d c = p - center;
      const double x = std::abs(c.dot(right)), y = std::abs(c.dot(up)), along = c.dot(dir);
      need = std::max({need, along + x / (tan_x * kFill), along + y / (tan_y * kFill)});
      need_h = std::max({need_h, y / kFill, x / (aspect * kFill)});
    }
    distance = need;
    half_h = need_h;
  }
  distance /= cam.zoom;
  half_h /= cam.zoom;
  f.target = center + cam.pan;
  f.eye = f.target + distance * dir;
  f.view = look_at(f.eye, f.target, up);
  const double to_center = (f.eye - orbit_center).norm();
  f.near = std::max(to_center - 2.0 * radius, distance * 0.02);
  f.far = to_center + 2.0 * radius;
  f.focal_px = 0.5 * h / tan_y;
  if (cam.orthographic) {
    f.projection = orthographic(-half_h * aspect, half_h * aspect, -half_h, half_h, f.near, f.far);
    f.ortho_px_per_unit = 0.5 * h / half_h;
  } else {
    f.projection = perspective(fov_y, aspect, f.near, f.far);
  }
  return f;
}

bool project_to_pixel(const CameraFrame& f, const Eigen::Vector3d& p, int w, int h, Eigen::Vector3d& pixel) {
  const Eigen::Vector4f clip = f.projection * f.view * Eigen::Vector4f(float(p.x()), float(p.y()), float(p.z()), 1.f);
  if (clip.w() <= 0) return false;
  const Eigen::Vector3f ndc = clip.head<3>() / clip.w();
  pixel = {(ndc.x() * 0.5 + 0.5) * w, (0.5 - ndc.y() * 0.5) * h, ndc.z()};
  return pixel.allFinite();  // a point (or frame) of NaNs has no pixel
}

}  // namespace telenano::render
