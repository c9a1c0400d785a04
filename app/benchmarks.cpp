// The list of benchmarks `telenano bench` runs, in this order.
#include "app/bench.hpp"

namespace telenano::app {

json::Value bench_height_map_ops(const BenchOptions& options);

const std::vector<Benchmark>& benchmarks() {
  static const std::vector<Benchmark> table = {
      {"heightmap", "plane levelling and bilinear resampling of a 1024x1024 map", bench_height_map_ops},
  };
  return table;
}

}  // namespace telenano::app
