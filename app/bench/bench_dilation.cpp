// Benchmark: the exact tip–sample dilation on a 1024x1024 particles sample
// (10 µm, the thesis' particle sizes, 2 µm tall at most), one core. Each case
// gives the median wall time and the median CPU time of the process (the
// latter is steadier on a shared machine; on an idle one they agree).
#include <ctime>
#include <string>

#include "app/bench/bench.hpp"
#include "physics/imaging/dilation.hpp"
#include "physics/imaging/virtual_sample.hpp"

namespace telenano::app {

namespace {
void time_case(json::Value& out, const std::string& name, const physics::VirtualSample& sample,
               const physics::TipShape& tip, int reps) {
  std::vector<double> wall_s, cpu_s;
  for (int i = 0; i < reps; ++i) {
    const double t0 = now_s();
    const std::clock_t c0 = std::clock();
    core::HeightMap image = physics::dilate(sample.surface, tip, sample.substrate);
    cpu_s.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
    wall_s.push_back(now_s() - t0);
    do_not_optimize(image.data[0]);
  }
  out[name + "_median_s"] = percentiles(wall_s).median;
  out[name + "_cpu_median_s"] = percentiles(cpu_s).median;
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
  time_case(out, "sphere_30nm", sample, physics::TipShape::sphere(30e-9), reps);
  time_case(out, "cone_20deg_30nm", sample, physics::TipShape::cone(20, 30e-9), reps);
  time_case(out, "cone_10deg_10nm", sample, physics::TipShape::cone(10, 10e-9), reps);
  return out;
}

}  // namespace telenano::app
