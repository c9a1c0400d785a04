// Benchmark: the exact tip–sample dilation on a 1024x1024 particles sample
// (10 µm, the thesis' particle sizes, 2 µm tall at most), one core.
#include "app/bench.hpp"
#include "physics/dilation.hpp"
#include "physics/virtual_sample.hpp"

namespace telenano::app {

namespace {
double median_seconds(const physics::VirtualSample& sample, const physics::TipShape& tip, int reps) {
  std::vector<double> seconds;
  for (int i = 0; i < reps; ++i) {
    const double t0 = now_s();
    physics::HeightMap image = physics::dilate(sample.surface, tip, sample.substrate);
    seconds.push_back(now_s() - t0);
    do_not_optimize(image.data[0]);
  }
  return percentiles(seconds).median;
}
}  // namespace

json::Value bench_dilation(const BenchOptions& options) {
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xres = spec.yres = 1024;
  const physics::VirtualSample sample = physics::make_sample(spec);
  const int reps = options.quick ? 1 : 5;
  json::Value out;
  out["pixels"] = 1024 * 1024;
  out["pixel_m"] = sample.surface.dx_m();
  out["sphere_30nm_median_s"] = median_seconds(sample, physics::TipShape::sphere(30e-9), reps);
  out["cone_20deg_30nm_median_s"] = median_seconds(sample, physics::TipShape::cone(20, 30e-9), reps);
  out["cone_10deg_10nm_median_s"] = median_seconds(sample, physics::TipShape::cone(10, 10e-9), reps);
  return out;
}

}  // namespace telenano::app
