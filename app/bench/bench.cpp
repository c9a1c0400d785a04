#include "app/bench/bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"

namespace telenano::app {

Percentiles percentiles(std::vector<double> s) {
  Percentiles p;
  if (s.empty()) return p;
  std::sort(s.begin(), s.end());
  auto at = [&](double q) { return s[std::min(s.size() - 1, std::size_t(q * double(s.size() - 1) + 0.5))]; };
  p.median = at(0.5);
  p.p99 = at(0.99);
  p.min = s.front();
  p.max = s.back();
  return p;
}

int cmd_bench(const Argv& argv) {
  std::string list;
  for (const auto& b : benchmarks()) list += std::string("\n  ") + b.name + ": " + b.summary;
  Args args("telenano bench", "[NAME...] [--quick]",
            "Run the speed benchmarks (all, or those named) and print their figures as one JSON object."
            "\nbenchmarks:" +
                list);
  args.flag("--quick", "fewer repetitions (for a smoke run; figures are less precise)");
  args.repeated_positional("NAME", "benchmarks to run (default: all of them)");
  if (!args.parse(argv)) return 0;
  BenchOptions options;
  options.quick = args.has("--quick");
  std::vector<const Benchmark*> chosen;
  for (const auto& name : args.positionals()) {
    auto it = std::find_if(benchmarks().begin(), benchmarks().end(), [&](const Benchmark& b) { return name == b.name; });
    if (it == benchmarks().end()) args.fail("unknown benchmark '" + name + "'");
    chosen.push_back(&*it);
  }
  if (chosen.empty())
    for (const auto& b : benchmarks()) chosen.push_back(&b);
  json::Value out;
  for (const Benchmark* b : chosen) {
    if (::isatty(STDERR_FILENO)) std::cerr << "bench " << b->name << " ...\n";  // progress, for a person watching
    out[b->name] = b->run(options);
  }
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
