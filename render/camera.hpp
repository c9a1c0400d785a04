// The orbit camera of the 3-D view: it circles a target point at a given
// azimuth and elevation; zoom moves it closer, pan slides the target in the
// view plane, reset restores the framing of the whole map. Angles in degrees
// as the command line gives them. Azimuth 0 looks from the front (from -y,
// so the map's top rows are at the back), positive turns the eye
// counter-clockwise seen from above; elevation 90 looks straight down.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace telenano::render {

struct OrbitCamera {
  // The ranges the command line and the app's scripts accept; rotate() and
  // zoom_by() stay inside them too.
  static constexpr double kMaxAbsAzimuthDeg = 360.0;
  static constexpr double kMinElevationDeg = -89.0, kMaxElevationDeg = 90.0;
  static constexpr double kMinZoom = 0.05, kMaxZoom = 500.0;

  double azimuth_deg = 30.0;
  double elevation_deg = 40.0;
  double zoom = 1.0;                          // 1 frames the whole map; 2 is twice as close
  Eigen::Vector3d pan = Eigen::Vector3d::Zero();  // target offset from the map's centre (graphics units)
  double fov_y_deg = 30.0;
  bool orthographic = false;  // parallel projection (side views, measurements)

  // Interaction (the app maps mouse drags and the wheel onto these).
  void rotate(double d_azimuth_deg, double d_elevation_deg);
  void zoom_by(double factor);
  // Slide the target by a drag of (dx_px, dy_px) in a viewport of that height.
  // `frame` is the current frame of this camera (camera_frame).
  void pan_pixels(double dx_px, double dy_px, const struct CameraFrame& frame);
  void reset();
  // This camera with every value finite and in its range: a non-finite
  // value at its default, the others clamped (camera_frame draws with it,
  // so no input gives a frame of NaNs).
  OrbitCamera bounded() const;
};

// Matrices and the eye for one frame, column-major like GL wants them.
struct CameraFrame {
  Eigen::Matrix4f view;
  Eigen::Matrix4f projection;
  Eigen::Vector3d eye;
  Eigen::Vector3d target;
  double focal_px = 1.0;  // perspective: pixels per unit of (lateral size / distance)
  double ortho_px_per_unit = 0.0;  // orthographic: pixels per graphics unit (0: perspective)
  double near = 0.01, far = 100.0;
  // Pixels covered by a length of `size` graphics units at `distance` from the eye.
  double pixels(double size, double distance) const {
    return ortho_px_per_unit > 0 ? size * ortho_px_per_unit : size * focal_px / std::max(distance, 1e-12);
  }
};

// `content` are points whose hull holds everything drawn (the corners of
// the map's blocks at their lowest and highest samples); `orbit_center` is
// what the camera turns around. At zoom 1 the view is centred on the
// content's projection and the camera stands where it just fits the
// viewport with a small margin, seen from its azimuth and elevation.
CameraFrame camera_frame(const OrbitCamera& camera, const Eigen::Vector3d& orbit_center,
                         const std::vector<Eigen::Vector3d>& content, int viewport_width_px, int viewport_height_px);

// Window pixel (x right, y down, origin top-left of the viewport) of a
// graphics point; z is the NDC depth. Returns false behind the eye.
bool project_to_pixel(const CameraFrame& frame, const Eigen::Vector3d& point, int viewport_width_px,
                      int viewport_height_px, Eigen::Vector3d& pixel);

Eigen::Matrix4f look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);
Eigen::Matrix4f perspective(double fov_y_rad, double aspect, double near, double far);
Eigen::Matrix4f orthographic(double left, double right, double bottom, double top, double near, double far);

}  // namespace telenano::render
