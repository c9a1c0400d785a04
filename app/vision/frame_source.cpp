#include "app/vision/frame_source.hpp"

#include <algorithm>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "physics/core/error.hpp"

namespace telenano::vision {

namespace {

core::Image from_bgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  if (bgr.channels() == 1) {
    cv::cvtColor(bgr, rgb, cv::COLOR_GRAY2RGB);
  } else if (bgr.channels() == 4) {
    cv::cvtColor(bgr, rgb, cv::COLOR_BGRA2RGB);
  } else {
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  }
  core::Image out(rgb.cols, rgb.rows, 3);
  for (int r = 0; r < rgb.rows; ++r) std::copy_n(rgb.ptr<std::uint8_t>(r), rgb.cols * 3, out.at(0, r));
  return out;
}

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(std::unique_ptr<cv::VideoCapture> cap, std::string what, bool loop)
      : cap_(std::move(cap)), what_(std::move(what)), loop_(loop) {}
  bool read(core::Image& frame) override {
    cv::Mat m;
    if (!cap_->read(m) || m.empty()) {
      if (!loop_) return false;
      cap_->set(cv::CAP_PROP_POS_FRAMES, 0);  // back to the start of the file
      if (!cap_->read(m) || m.empty()) return false;
    }
    frame = from_bgr(m);
    return true;
  }
  std::string describe() const override { return what_; }

 private:
  std::unique_ptr<cv::VideoCapture> cap_;
  std::string what_;
  bool loop_;
};

class FunctionSource final : public FrameSource {
 public:
  FunctionSource(std::string what, std::function<core::Image()> f) : what_(std::move(what)), f_(std::move(f)) {}
  bool read(core::Image& frame) override {
    frame = f_();
    return !frame.empty();
  }
  std::string describe() const override { return what_; }

 private:
  std::string what_;
  std::function<core::Image()> f_;
};

// OpenCV's logger and FFmpeg print their own lines on stderr (a warning per
// bad frame); the command line promises one line per failure, which is ours.
void quiet_video_backends() {
  static const bool done = [] {
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET, read when the backend loads
    return true;
  }();
  (void)done;
}

}  // namespace

std::unique_ptr<FrameSource> open_camera_source(int index) {
  quiet_video_backends();
  auto cap = std::make_unique<cv::VideoCapture>(index);
  if (!cap->isOpened()) throw InputError("camera " + std::to_string(index) + ": cannot open the device");
  return std::make_unique<CaptureSource>(std::move(cap), "camera " + std::to_string(index), false);
}

std::unique_ptr<FrameSource> open_video_source(const std::string& path, bool loop) {
  quiet_video_backends();
  auto cap = std::make_unique<cv::VideoCapture>(path);
  if (!cap->isOpened()) throw FileError(path, "cannot open as a video");
  auto src = std::make_unique<CaptureSource>(std::move(cap), "video " + path, loop);
  core::Image probe;
  if (!src->read(probe)) throw FileError(path, "the video has no frame");
  // Rewind so the first read() gives the first frame again.
  auto again = std::make_unique<cv::VideoCapture>(path);
  return std::make_unique<CaptureSource>(std::move(again), "video " + path, loop);
}

std::unique_ptr<FrameSource> synthetic_source(std::string description, std::function<core::Image()> f) {
  if (!f) throw InputError("synthetic frame source: no renderer");
  return std::make_unique<FunctionSource>(std::move(description), std::move(f));
}

void write_video(const std::string& path, const std::vector<core::Image>& frames, double fps) {
  if (frames.empty()) throw InputError("video " + path + ": no frames");
  const int w = frames[0].width, h = frames[0].height;
  quiet_video_backends();
  cv::VideoWriter out(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(w, h), true);
  if (!out.isOpened()) throw FileError(path, "cannot open for writing as an MJPG video");
  for (const core::Image& f : frames) {
    if (f.width != w || f.height != h || f.channels < 3) throw InputError("video " + path + ": frames differ in size");
    cv::Mat rgb(h, w, f.channels == 4 ? CV_8UC4 : CV_8UC3, const_cast<std::uint8_t*>(f.pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, f.channels == 4 ? cv::COLOR_RGBA2BGR : cv::COLOR_RGB2BGR);
    out.write(bgr);
  }
}

FrameSourceSpec FrameSourceSpec::parse(const std::string& text) {
  FrameSourceSpec spec;
  if (text.rfind("camera:", 0) == 0) {
    const std::string n = text.substr(7);
    if (n.empty() || n.size() > 3 || !std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw InputError("frame source '" + text + "': camera:N needs a device index N (0-999)");
    spec.kind = Kind::camera;
    spec.camera_index = std::stoi(n);
    return spec;
  }
  if (text.rfind("file:", 0) == 0) {
    if (text.size() == 5) throw InputError("frame source 'file:': no path");
    spec.kind = Kind::file;
    spec.path = text.substr(5);
    return spec;
  }
  if (text == "synthetic") return spec;
  throw InputError("frame source '" + text + "': expected camera:N, file:PATH or synthetic");
}

std::string FrameSourceSpec::to_string() const {
  switch (kind) {
    case Kind::camera: return "camera:" + std::to_string(camera_index);
    case Kind::file: return "file:" + path;
    case Kind::synthetic: break;
  }
  return "synthetic";
}

std::unique_ptr<FrameSource> open_frame_source(const FrameSourceSpec& spec, std::function<core::Image()> synthetic) {
  switch (spec.kind) {
    case FrameSourceSpec::Kind::camera: return open_camera_source(spec.camera_index);
    case FrameSourceSpec::Kind::file: return open_video_source(spec.path);
    case FrameSourceSpec::Kind::synthetic: break;
  }
  if (!synthetic) throw InputError("frame source 'synthetic': no virtual sample to show");
  return synthetic_source("synthetic OM view", std::move(synthetic));
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, std::function<core::Image()> synthetic) {
  return open_frame_source(FrameSourceSpec::parse(spec), std::move(synthetic));
}

}  // namespace telenano::vision
