// Benchmark: height-map operations a viewer runs on load.
#include <cmath>

#include "app/bench/bench.hpp"
#include "physics/core/height_map_ops.hpp"

namespace telenano::app {

json::Value bench_height_map_ops(const BenchOptions& options) {
  core::HeightMap map(1024, 1024, 10e-6, 10e-6);
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c) map.at(c, r) = 1e-9 * std::sin(0.05 * c) + 1e-3 * map.y_of_row(r);
  const int reps = options.quick ? 2 : 10;
  std::vector<double> level_s, resample_s;
  for (int i = 0; i < reps; ++i) {
    core::HeightMap m = map;
    double t0 = now_s();
    core::level_plane(m);
    level_s.push_back(now_s() - t0);
    t0 = now_s();
    auto r = core::resample_bilinear(m, 512, 512);
    resample_s.push_back(now_s() - t0);
    do_not_optimize(r.data[0]);
  }
  json::Value out;
  out["level_plane_1024_median_s"] = percentiles(level_s).median;
  out["resample_to_512_median_s"] = percentiles(resample_s).median;
  return out;
}

}  // namespace telenano::app
