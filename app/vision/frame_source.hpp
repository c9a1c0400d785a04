// The frame sources of the OM panel: a camera by device index or a video
// file (OpenCV VideoCapture), the synthetic view of the virtual rig
// (app/vision/om_camera.hpp) as a function, and MJPG recordings. Apart from
// the synthetic camera because OpenCV's videoio (ffmpeg, GStreamer) is the
// heaviest library of all: only the executable that opens a video links it
// (docs/architecture.md, "Start-up").
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "physics/core/image.hpp"

namespace telenano::vision {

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
