#include "app/vision/accuracy.hpp"

#include <chrono>
#include <cmath>

#include "app/vision/om_camera.hpp"
#include "physics/core/seeded_random.hpp"

namespace telenano::vision {

const std::vector<ImagingCondition>& imaging_conditions() {
  static const std::vector<ImagingCondition> c = {
      {"clean", 0.0, 0.5e-6},
      {"camera", 1.5 / 255, 0.5e-6},
      {"noisy-blurred", 6.0 / 255, 0.9e-6},
  };
  return c;
}

std::vector<DetectorAccuracy> measure_detector_accuracy(int trials, std::uint64_t seed, double click_spread) {
  std::vector<DetectorAccuracy> out;
  const DetectMethod methods[] = {DetectMethod::threshold, DetectMethod::components, DetectMethod::ellipse};
  for (const ImagingCondition& cond : imaging_conditions())
    for (double radius : {1e-6, 0.5e-6}) {
      // The same particles and clicks for every method.
      OmCamera cam = thesis_camera();
      cam.cantilever = false;
      cam.noise = cond.noise;
      cam.resolution_m = cond.resolution_m;
      core::SeededRandom rng(seed);
      struct Trial {
        core::Image image;
        Eigen::Vector2d truth, click;
      };
      std::vector<Trial> set;
      const Eigen::Vector2d tip(0, 0);
      const int half = 40;
      for (int k = 0; k < trials; ++k) {
        // A particle at a random sub-pixel place in the field.
        const Eigen::Vector2d px(200 + 240 * rng.uniform(), 150 + 200 * rng.uniform());
        const Eigen::Vector2d q = cam.sample_of(px, tip);
        core::ParticleState p;
        p.center_m = Eigen::Vector3d(q.x(), q.y(), radius);
        p.radius_m = radius;
        const Roi roi{int(px.x()) - half, int(px.y()) - half, 2 * half, 2 * half};
        Trial t;
        t.image = render_om_frame(cam, tip, {p}, roi, seed + std::uint64_t(k));
        t.truth = px - Eigen::Vector2d(roi.x0, roi.y0);
        const double rr = click_spread * radius / cam.frame.scale_m_per_px * std::sqrt(rng.uniform());
        const double a = 2 * 3.14159265358979323846 * rng.uniform();
        t.click = t.truth + rr * Eigen::Vector2d(std::cos(a), std::sin(a));
        set.push_back(std::move(t));
      }
      for (DetectMethod m : methods) {
        DetectorAccuracy acc;
        acc.method = detect_method_name(m);
        acc.condition = cond.name;
        acc.radius_m = radius;
        acc.trials = trials;
        DetectOptions o;
        o.method = m;
        o.expected_radius_px = radius / cam.frame.scale_m_per_px;
        double sum = 0, sum2 = 0, seconds = 0;
        for (const Trial& t : set) {
          const auto t0 = std::chrono::steady_clock::now();
          const Detection d = detect_particle(t.image, t.click, o);
          seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (!d.found) continue;
          const double e = (d.center_px - t.truth).norm();
          ++acc.found;
          sum += e, sum2 += e * e;
          acc.max_error_px = std::max(acc.max_error_px, e);
        }
        if (acc.found > 0) {
          acc.mean_error_px = sum / acc.found;
          acc.rms_error_px = std::sqrt(sum2 / acc.found);
        }
        acc.ms_per_detection = trials > 0 ? 1e3 * seconds / trials : 0;
        out.push_back(acc);
      }
    }
  return out;
}

}  // namespace telenano::vision
