// Marks drawn on OM frames (OpenCV): detections, targets, the tip, plans and
// the predictive display, for the pictures of docs/pushing.md and the
// pushing mode's panel. Coordinates are continuous pixels (app/vision/om_frame.hpp).
#pragma once

#include <Eigen/Core>
#include <string>

#include "physics/core/image.hpp"

namespace telenano::vision {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
constexpr Rgb kMarkDetected{40, 200, 255}, kMarkTarget{255, 60, 60}, kMarkTip{255, 255, 255},
    kMarkPlan{90, 255, 90}, kMarkPredicted{255, 140, 0}, kMarkHxy{200, 80, 255};

void draw_circle(core::Image& img, const Eigen::Vector2d& c, double radius_px, Rgb colour, int thickness = 1,
                 bool dashed = false);
void draw_cross(core::Image& img, const Eigen::Vector2d& c, double size_px, Rgb colour, int thickness = 1);
void draw_x(core::Image& img, const Eigen::Vector2d& c, double size_px, Rgb colour, int thickness = 1);
void draw_line(core::Image& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness = 1);
void draw_arrow(core::Image& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb colour, int thickness = 1);
// Text with a dark outline so it reads on any background; `at` is the baseline start.
void draw_label(core::Image& img, const Eigen::Vector2d& at, const std::string& text, Rgb colour, double scale = 0.45);
// Nearest-neighbour enlargement (to look at sub-pixel marks).
core::Image enlarge(const core::Image& img, int factor);
// A region of an image.
core::Image crop_image(const core::Image& img, int x0, int y0, int width, int height);

}  // namespace telenano::vision
