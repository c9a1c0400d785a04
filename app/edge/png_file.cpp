#include "app/edge/png_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::edge {

void write_png(const core::Image& image, const std::string& path) {
  if (image.channels != 3 && image.channels != 4) throw FileError(path, "only RGB or RGBA images are written");
  const cv::Mat src(image.height, image.width, image.channels == 4 ? CV_8UC4 : CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(src, bgr, image.channels == 4 ? cv::COLOR_RGBA2BGR : cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw FileError(path, std::string("cannot write PNG: ") + e.what());
  }
  if (!ok) throw FileError(path, "cannot write PNG (folder missing or not writable?)");
}

core::Image read_png(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw FileError(path, "cannot read as an image");
  cv::Mat rgba;
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  core::Image out(rgba.cols, rgba.rows, 4);
  for (int y = 0; y < rgba.rows; ++y)
    std::memcpy(out.at(0, y), rgba.ptr(y), std::size_t(rgba.cols) * 4);
  return out;
}

}  // namespace telenano::edge
