// `telenano bench [NAME...]`: the project's speed measurements. Each benchmark
// is a function returning one JSON object of named figures (with units in
// the key names); the command prints {"NAME": {...}, ...} on stdout.
// Benchmarks live in app/bench/bench_<name>.cpp and are listed in benchmarks().
#pragma once

#include <chrono>
#include <vector>

#include "app/cli/commands.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

struct BenchOptions {
  bool quick = false;  // fewer repetitions (used by the smoke test)
};

struct Benchmark {
  const char* name;
  const char* summary;
  json::Value (*run)(const BenchOptions& options);
};

const std::vector<Benchmark>& benchmarks();

// `telenano bench [NAME...]`.
int cmd_bench(const Argv& args);

// Wall-clock seconds on a monotonic clock.
inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Median and 99th percentile of a list of samples (sorted copy).
struct Percentiles {
  double median = 0, p99 = 0, min = 0, max = 0;
};
Percentiles percentiles(std::vector<double> samples);

// Keeps the optimizer from discarding a computed value.
template <class T>
inline void do_not_optimize(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

}  // namespace telenano::app
