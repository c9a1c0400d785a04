// The pictures of the task-based walk-through (docs/pushing.md, Sec. 13),
// drawn from what the assembly session (app/tasks/assembly_session.hpp) saw:
// the plan on the frozen OM frame, the predictive display during a push,
// the final frame, a detection close-up, and the calibration and
// deflection plots. Pixels are continuous (app/vision/om_frame.hpp).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/vision/om_frame.hpp"
#include "physics/core/image.hpp"

namespace telenano::tasks {

struct PictureParticle {
  int id = 0;
  Eigen::Vector2d pixel{0, 0};
  double radius_px = 0;
};
struct PictureLeg {
  Eigen::Vector2d from{0, 0}, to{0, 0}, landing{0, 0};
  int order = 0;  // 1-based push number, 0 for a second leg
};

// The region around a set of points, padded and clipped to the image.
struct PictureRegion {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};
PictureRegion region_around(const std::vector<Eigen::Vector2d>& points, double pad_px, int image_width,
                            int image_height);

// The frozen frame with the detections, the targets, the planned pushes
// (arrows, tip landing points, order) and the calibrated tip; cropped.
core::Image picture_plan(const core::Image& frozen, const std::vector<PictureParticle>& detected,
                           const std::vector<Eigen::Vector2d>& targets, const std::vector<PictureLeg>& legs,
                           const Eigen::Vector2d& tip, const PictureRegion& region);
// A live frame during a push, around the tip, enlarged twice: the model's
// particle (dashed circle), the H_xy estimate (cross), the target and a label.
core::Image picture_predictive(const core::Image& live, const Eigen::Vector2d& model, const Eigen::Vector2d& hxy,
                                 const Eigen::Vector2d& target, const Eigen::Vector2d& tip, double radius_px,
                                 const std::string& label);
// The final frame: targets as rings, post-push detections as dots; cropped.
core::Image picture_final(const core::Image& frame, const std::vector<Eigen::Vector2d>& targets,
                            const std::vector<Eigen::Vector2d>& detected, double radius_px, const Eigen::Vector2d& tip,
                            const PictureRegion& region);
// One particle enlarged 8x: the click, the true centre and each detector's.
struct DetectorMark {
  std::string name;
  Eigen::Vector2d centre{0, 0};
  bool found = false;
};
core::Image picture_detection(const core::Image& frame, const Eigen::Vector2d& truth, const Eigen::Vector2d& click,
                                const std::vector<DetectorMark>& marks, int half_px = 22, int factor = 8);

struct ScanObservation {
  Eigen::Vector2d stage_m{0, 0}, pixel{0, 0};
};
// Fig. 7.7 and 7.10: the tracked particle in pixels with the fitted frame,
// its residuals, and the two contact-mode lines with their fits.
void plot_calibration(const std::string& path, const std::vector<ScanObservation>& scan, const vision::OmFrame& fit,
                      const std::vector<double> line_s[2], const std::vector<double> line_z[2]);
// The deflection of a push against the predictive model's (whole push in
// 20 ms means, and the first 0.4 s after the touch sample by sample).
void plot_push_trace(const std::string& path, const std::vector<double>& t_s, const std::vector<double>& measured_V,
                     const std::vector<double>& model_V, double touch_s);

}  // namespace telenano::tasks
