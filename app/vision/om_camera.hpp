// The optical microscope's camera on the virtual rig: the synthetic OM image
// (app/vision/om_synthetic.hpp) seen through a camera that is rotated, skewed and
// mirrored against the stage axes by a known OmFrame (Eq. 7.14) — the truth
// the frame calibration must recover. Also the frame sources of the OM
// panel: a camera by device index or a video file (OpenCV VideoCapture), or
// this synthetic view.
//
// Frames: the camera's OmFrame maps pixels to the lab, the stage-axis frame
// fixed to the AFM head with its origin at the tip (so the tip is seen at
// frame.to_pixel(0)); a sample point q is at lab position q - q_tip, with
// q_tip the sample point under the tip.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/vision/om_frame.hpp"
#include "physics/core/image.hpp"
#include "physics/core/scene.hpp"

namespace telenano::vision {

struct OmCamera {
  vision::OmFrame frame;  // pixel -> lab (relative to the tip)
  int width = 640, height = 480;     // Sec. 3.2.1
  double resolution_m = 0.5e-6;      // PSF FWHM (Table 3.1)
  double noise = 1.5 / 255;          // camera noise (of full scale)
  bool cantilever = true;
  double cantilever_angle_deg = 0;   // beam direction in the lab: 0 toward -y, 90 toward +x
  int supersampling = 3;
  std::uint64_t seed = 1;

  Eigen::Vector2d tip_pixel() const { return frame.to_pixel(Eigen::Vector2d::Zero()); }
  // Where a sample point appears with the tip over `tip_on_sample`.
  Eigen::Vector2d pixel_of(const Eigen::Vector2d& sample_m, const Eigen::Vector2d& tip_on_sample_m) const;
  Eigen::Vector2d sample_of(const Eigen::Vector2d& pixel, const Eigen::Vector2d& tip_on_sample_m) const;
};

// A camera like the thesis' (Sec. 3.2.1, Eq. 7.14): 95 nm/pixel, mirrored
// x, the axes rotated by phi and gamma, the tip seen at pixel `tip_px`.
OmCamera thesis_camera(double phi_deg = 2.0, double gamma_deg = 2.6, const Eigen::Vector2d& tip_px = {320, 60});

struct Roi {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// What the camera sees (RGB) with the tip over `tip_on_sample` and these
// particles (sample frame), over the whole frame or a region of it (the
// image then holds only the region; its pixel (0, 0) is the region's
// corner). The substrate is flat Si.
core::Image render_om_frame(const OmCamera& camera, const Eigen::Vector2d& tip_on_sample_m,
                              const std::vector<core::ParticleState>& particles,
                              const std::optional<Roi>& roi = std::nullopt, std::uint64_t seed = 1);

// A source of frames for the OM panel.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame (RGB); false when none came (end of a file, camera gone).
  virtual bool read(core::Image& frame) = 0;
  virtual std::string describe() const = 0;
};

// Camera by index (OpenCV VideoCapture); InputError when it cannot open.
std::unique_ptr<FrameSource> open_camera_source(int device_index);
// Video file (or image sequence pattern, as VideoCapture takes it), looped
// when `loop`; FileError when it cannot be opened or has no frame.
std::unique_ptr<FrameSource> open_video_source(const std::string& path, bool loop = true);
// Frames from a function (the synthetic view of the virtual sample).
std::unique_ptr<FrameSource> synthetic_source(std::string description,
                                              std::function<core::Image()> render_frame);
// Frames (RGB, equal sizes) to a video file (MJPG in an AVI container) at
// `fps`: recordings of the OM panel. FileError when it cannot be written.
void write_video(const std::string& path, const std::vector<core::Image>& frames, double fps = 10);

// Where the OM panel's frames come from: the virtual rig's synthetic view,
// a camera by device index, or a video file; written "synthetic",
// "camera:N", "file:PATH" in scripts and readouts.
struct FrameSourceSpec {
  enum class Kind { synthetic, camera, file };
  Kind kind = Kind::synthetic;
  int camera_index = 0;  // camera: the device index, 0-999
  std::string path;      // file: the video (or image sequence)
  // telenano::InputError naming what is wrong with `text`.
  static FrameSourceSpec parse(const std::string& text);
  std::string to_string() const;
};

// Opens a source (synthetic needs `synthetic`, the function that renders a frame).
std::unique_ptr<FrameSource> open_frame_source(const FrameSourceSpec& spec,
                                               std::function<core::Image()> synthetic = nullptr);
// The same from its text ("camera:N", "file:PATH" or "synthetic").
std::unique_ptr<FrameSource> open_frame_source(const std::string& spec,
                                               std::function<core::Image()> synthetic = nullptr);

}  // namespace telenano::vision
