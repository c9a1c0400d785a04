#include "app/tasks/assembly_pictures.hpp"

#include <algorithm>
#include <cmath>

#include "app/edge/line_plot.hpp"
#include "app/tasks/surface_tilt.hpp"
#include "app/vision/overlay.hpp"

namespace telenano::tasks {

using Eigen::Vector2d;

PictureRegion region_around(const std::vector<Vector2d>& points, double pad, int w, int h) {
  Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Vector2d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (points.empty()) return {0, 0, w, h};
  PictureRegion r;
  r.x0 = std::clamp(int(std::floor(lo.x() - pad)), 0, w - 1);
  r.y0 = std::clamp(int(std::floor(lo.y() - pad)), 0, h - 1);
  r.width = std::clamp(int(std::ceil(hi.x() + pad)) - r.x0, 1, w - r.x0);
  r.height = std::clamp(int(std::ceil(hi.y() + pad)) - r.y0, 1, h - r.y0);
  return r;
}

namespace {

core::Image cropped(const core::Image& img, const PictureRegion& r) {
  return vision::crop_image(img, r.x0, r.y0, r.width, r.height);
}

}  // namespace

core::Image picture_plan(const core::Image& frozen, const std::vector<PictureParticle>& detected,
                           const std::vector<Vector2d>& targets, const std::vector<PictureLeg>& legs, const Vector2d& tip,
                           const PictureRegion& region) {
  core::Image img = frozen;
  // Labels beside the marks, clear of the push through them: a particle's
  // number across its first push, the push number beyond the landing point.
  auto label_at = [&](const Vector2d& centre, const std::string& text, vision::Rgb colour) {
    vision::draw_label(img, centre + Vector2d(-4.5 * double(text.size()), 5), text, colour);
  };
  for (const auto& p : detected) {
    vision::draw_circle(img, p.pixel, p.radius_px + 3, vision::kMarkDetected, 1);
    Vector2d side(0.7, -0.7);
    for (const auto& l : legs)
      if (l.order > 0 && (l.from - p.pixel).norm() < p.radius_px + 1 && (l.to - l.from).norm() > 1) {
        const Vector2d d = (l.to - l.from).normalized();
        side = Vector2d(-d.y(), d.x());
        if (side.y() > 0) side = -side;
      }
    label_at(p.pixel + (p.radius_px + 10) * side, std::to_string(p.id), vision::kMarkDetected);
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    vision::draw_x(img, targets[t], 4, vision::kMarkTarget, 2);
    vision::draw_label(img, targets[t] + Vector2d(6, 16), "T" + std::to_string(t), vision::kMarkTarget);
  }
  for (const auto& l : legs) {
    vision::draw_arrow(img, l.from, l.to, vision::kMarkPlan, 1);
    vision::draw_line(img, l.landing, l.from, vision::kMarkPlan, 1);
    vision::draw_circle(img, l.landing, 2.5, vision::kMarkPlan, 1);
    if (l.order > 0 && (l.landing - l.from).norm() > 1)
      label_at(l.landing + 13 * (l.landing - l.from).normalized(), "#" + std::to_string(l.order), vision::kMarkPlan);
  }
  vision::draw_cross(img, tip, 7, vision::kMarkTip, 1);
  vision::draw_label(img, tip + Vector2d(9, -6), "tip M", vision::kMarkTip);
  return cropped(img, region);
}

core::Image picture_predictive(const core::Image& live, const Vector2d& model, const Vector2d& hxy,
                                 const Vector2d& target, const Vector2d& tip, double radius_px, const std::string& label) {
  // Around the tip, 2x: 220 x 150 px of the frame.
  const PictureRegion r = region_around({tip + Vector2d(-110, -45), tip + Vector2d(110, 105)}, 0, live.width, live.height);
  core::Image big = vision::enlarge(cropped(live, r), 2);
  const Vector2d o(r.x0, r.y0);
  auto at = [&](const Vector2d& p) { return 2.0 * (p - o); };
  vision::draw_circle(big, at(model), 2 * radius_px, vision::kMarkPredicted, 2, true);
  vision::draw_cross(big, at(hxy), 6, vision::kMarkHxy, 1);
  vision::draw_x(big, at(target), 7, vision::kMarkTarget, 2);
  vision::draw_cross(big, at(tip), 8, vision::kMarkTip, 1);
  vision::draw_label(big, Vector2d(8, big.height - 10), label, vision::kMarkPredicted, 0.5);
  // The legend.
  vision::draw_label(big, Vector2d(8, 18), "dashed: model particle", vision::kMarkPredicted, 0.45);
  vision::draw_label(big, Vector2d(8, 36), "+ H_xy estimate (Eq. 7.13)", vision::kMarkHxy, 0.45);
  vision::draw_label(big, Vector2d(8, 54), "x target", vision::kMarkTarget, 0.45);
  vision::draw_label(big, Vector2d(8, 72), "+ tip", vision::kMarkTip, 0.45);
  return big;
}

core::Image picture_final(const core::Image& frame, const std::vector<Vector2d>& targets,
                            const std::vector<Vector2d>& detected, double radius_px, const Vector2d& tip,
                            const PictureRegion& region) {
  core::Image img = frame;
  for (const Vector2d& t : targets) vision::draw_circle(img, t, radius_px + 5, vision::kMarkTarget, 1);
  for (const Vector2d& d : detected) vision::draw_circle(img, d, 1.5, vision::kMarkDetected, 2);
  vision::draw_cross(img, tip, 7, vision::kMarkTip, 1);
  // Room for the legend below the marks, where the frame allows.
  PictureRegion r = region;
  r.height = std::min(r.height + 40, frame.height - r.y0);
  core::Image out = cropped(img, r);
  vision::draw_label(out, Vector2d(6, out.height - 26), "o target", vision::kMarkTarget, 0.45);
  vision::draw_label(out, Vector2d(6, out.height - 8), "* detected after the pushes", vision::kMarkDetected, 0.45);
  return out;
}

core::Image picture_detection(const core::Image& frame, const Vector2d& truth, const Vector2d& click,
                                const std::vector<DetectorMark>& marks, int half, int factor) {
  const int x0 = int(std::floor(truth.x())) - half, y0 = int(std::floor(truth.y())) - half;
  core::Image big = vision::enlarge(vision::crop_image(frame, x0, y0, 2 * half, 2 * half), factor);
  const Vector2d o(x0, y0);
  auto at = [&](const Vector2d& p) { return double(factor) * (p - o); };
  vision::draw_x(big, at(click), 6, vision::kMarkTip, 2);
  vision::draw_label(big, at(click) + Vector2d(8, -6), "click", vision::kMarkTip);
  const vision::Rgb colours[] = {vision::kMarkPredicted, vision::kMarkDetected, vision::kMarkHxy};
  int k = 0;
  for (const auto& m : marks) {
    if (!m.found) continue;
    const vision::Rgb c = colours[k % 3];
    vision::draw_cross(big, at(m.centre), 10, c, 2);
    vision::draw_label(big, Vector2d(8, 18 + 18 * k), m.name, c, 0.5);
    ++k;
  }
  vision::draw_circle(big, at(truth), 3, vision::kMarkTarget, 2);
  vision::draw_label(big, Vector2d(8, big.height - 10), "red: true centre", vision::kMarkTarget, 0.5);
  return big;
}

void plot_calibration(const std::string& path, const std::vector<ScanObservation>& scan, const vision::OmFrame& fit,
                      const std::vector<double> line_s[2], const std::vector<double> line_z[2]) {
  edge::PlotSeries seen{{}, {}, "detected centre", 0x1f77b4, false, true};
  edge::PlotSeries model{{}, {}, "Eq. 7.14 fit", 0xd62728, false, false};
  edge::PlotSeries rx{{}, {}, "x residual", 0x1f77b4, false, true}, ry{{}, {}, "y residual", 0x2ca02c, false, true};
  for (std::size_t i = 0; i < scan.size(); ++i) {
    seen.x.push_back(scan[i].pixel.x()), seen.y.push_back(-scan[i].pixel.y());
    const Vector2d p = fit.to_pixel(scan[i].stage_m);
    model.x.push_back(p.x()), model.y.push_back(-p.y());
    rx.x.push_back(double(i)), rx.y.push_back(scan[i].pixel.x() - p.x());
    ry.x.push_back(double(i)), ry.y.push_back(scan[i].pixel.y() - p.y());
  }
  std::vector<edge::PlotSeries> lines;
  const char* axis[2] = {"x", "y"};
  for (int k = 0; k < 2; ++k) {
    if (line_s[k].size() < 3) continue;
    const tasks::LineFit lf = tasks::fit_scan_line(line_s[k], line_z[k]);
    edge::PlotSeries pts{{}, {}, std::string("line along ") + axis[k], k == 0 ? 0x1f77b4u : 0x2ca02cu, false, true};
    edge::PlotSeries f{{}, {}, std::string("fit ") + axis[k], k == 0 ? 0xd62728u : 0x9467bdu, true, false};
    for (std::size_t i = 0; i < line_s[k].size(); ++i) {
      pts.x.push_back(line_s[k][i] * 1e6), pts.y.push_back((line_z[k][i] - lf.intercept_m) * 1e9);
      f.x.push_back(line_s[k][i] * 1e6), f.y.push_back(lf.slope * line_s[k][i] * 1e9);
    }
    lines.push_back(pts);
    lines.push_back(f);
  }
  edge::write_plot_png(path,
                 {edge::PlotPanel{"tracked particle, 5x5 scan (Fig. 7.7)", "x_p [px]", "-y_p [px]", {model, seen}},
                  edge::PlotPanel{"residuals of the Eq. 7.14 fit", "scan point", "[px]", {rx, ry}},
                  edge::PlotPanel{"contact-mode lines (Fig. 7.10)", "tip travel over the sample [um]", "height [nm]", lines}},
                 900, 250);
}

void plot_push_trace(const std::string& path, const std::vector<double>& t, const std::vector<double>& v,
                     const std::vector<double>& model, double touch_s) {
  edge::PlotSeries mean_meas{{}, {}, "measured (20 ms means)", 0x1f77b4}, mean_model{{}, {}, "predictive model", 0xff7f0e, true};
  edge::PlotSeries raw_meas{{}, {}, "measured", 0x1f77b4}, raw_model{{}, {}, "predictive model", 0xff7f0e, true};
  const double bin = 0.02;
  double s1 = 0, s2 = 0, t0 = t.empty() ? 0 : t.front();
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    s1 += v[i], s2 += model[i], ++n;
    if (t[i] - t0 >= bin || i + 1 == t.size()) {
      mean_meas.x.push_back(t0 + 0.5 * bin), mean_meas.y.push_back(s1 / n);
      mean_model.x.push_back(t0 + 0.5 * bin), mean_model.y.push_back(s2 / n);
      s1 = s2 = 0, n = 0, t0 = t[i];
    }
    if (t[i] >= touch_s - 0.05 && t[i] <= touch_s + 0.4) {
      raw_meas.x.push_back(t[i]), raw_meas.y.push_back(v[i]);
      raw_model.x.push_back(t[i]), raw_model.y.push_back(model[i]);
    }
  }
  edge::write_plot_png(path,
                 {edge::PlotPanel{"deflection during a push (Steps 8-10)", "t [s]", "[V]", {mean_meas, mean_model}},
                  edge::PlotPanel{"the first 0.4 s after the touch, every 1 ms sample", "t [s]", "[V]", {raw_meas, raw_model}}},
                 900, 240);
}

}  // namespace telenano::tasks
