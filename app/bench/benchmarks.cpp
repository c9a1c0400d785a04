// The list of benchmarks `telenano bench` runs, in this order.
#include "app/bench/bench.hpp"

namespace telenano::app {

json::Value bench_height_map_ops(const BenchOptions& options);
json::Value bench_dilation(const BenchOptions& options);
json::Value bench_io(const BenchOptions& options);
json::Value bench_md(const BenchOptions& options);
json::Value bench_dynamics(const BenchOptions& options);
json::Value bench_tick(const BenchOptions& options);
json::Value bench_realtime(const BenchOptions& options);
json::Value bench_render(const BenchOptions& options);
json::Value bench_push(const BenchOptions& options);
json::Value bench_detect(const BenchOptions& options);
json::Value bench_startup(const BenchOptions& options);
json::Value bench_convert(const BenchOptions& options);
json::Value bench_snapshot(const BenchOptions& options);
json::Value bench_render_large(const BenchOptions& options);
json::Value bench_pick(const BenchOptions& options);
json::Value bench_link(const BenchOptions& options);

const std::vector<Benchmark>& benchmarks() {
  static const std::vector<Benchmark> table = {
      {"heightmap", "plane levelling and bilinear resampling of a 1024x1024 map", bench_height_map_ops},
      {"render", "3-D view at 1280x800: LOD vs naive full mesh on a 1024x1024 map, pixel diff; 4096x4096 load+draw",
       bench_render},
      {"dilation", "exact tip dilation of a 1024x1024 particles sample (30 nm sphere, cones)", bench_dilation},
      {"io", "read/write a 4096x4096 .gwy and .gsf, a 1024x1024 .txt and 16-bit .png", bench_io},
      {"md", "Maugis-Dugdale contact: exact solver per point, table evaluations/s and error", bench_md},
      {"dynamics", "probe ticks (stage + cantilever + electronics, MD), stage ticks, thesis-si-si force curves",
       bench_dynamics},
      {"tick", "one teleoperation tick: FRS + safety + Nano Simulator (MD table, stage, cantilever), median/p99", bench_tick},
      {"realtime", "the 1 kHz loop thread on the wall clock for 60 s with a core kept busy: misses, p99 period error",
       bench_realtime},
      {"push", "the 11 um push at 1 um/s of Sec. 7.6.3 (thesis-7.5.4, and its sliding/stick-slip variants) vs real time",
       bench_push},
      {"detect", "OM particle detectors at a click on the synthetic view: error vs the true centre, ms per detection",
       bench_detect},
      {"startup", "telenano info of an 8x8 .gsf and --help against gwyddion --convert-to-gwy/--identify of it",
       bench_startup},
      {"convert", "telenano convert of a 4096x4096 .gsf to .gwy against Gwyddion and cp (time, peak memory)",
       bench_convert},
      {"snapshot", "telenano snapshot --sample particles at 320x240 (3-D, OM, composite), wall clock", bench_snapshot},
      {"render-large", "3-D view at 1280x800: a 4096x4096 map's LOD frame against the 1024x1024 one",
       bench_render_large},
      {"pick", "3-D picks on a 32x20 pixel grid at 1280x800 on 4096x4096 and 1024x1024 maps", bench_pick},
      {"link", "teleoperation over the link: touch-si/touch-mica x scheme x round trip x loss (docs/network.md)",
       bench_link},
  };
  return table;
}

}  // namespace telenano::app
