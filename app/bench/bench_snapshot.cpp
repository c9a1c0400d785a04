// Benchmark `snapshot`: `telenano snapshot --sample particles --width 320
// --height 240` (a 512x512 virtual sample; the golden tests and users'
// scripts make hundreds) as a user runs it, through the front, wall clock
// from start to exit; the 3-D view (the default), the OM view and the
// composite take turns round by round. The command's own split (setup_ms:
// context, renderer, map, OM image; draw_ms: drawing and reading back) is
// the median of what it printed. Goal (issue 12): <= 300 ms wall for the
// 3-D view.
#include <cmath>

#include "app/bench/bench.hpp"
#include "app/bench/bench_process.hpp"

namespace telenano::app {

namespace {

// A number from the JSON line a snapshot printed (NaN when absent).
double printed(const std::string& path, const char* key) {
  try {
    if (const json::Value* x = json::parse_file(path).find(key)) return x->as_number();
  } catch (const std::exception&) {
  }
  return std::nan("");
}

}  // namespace

json::Value bench_snapshot(const BenchOptions& options) {
  const ScratchDir dir("telenano-bench-snapshot");
  const std::string front = sibling_path("telenano");
  struct View {
    const char* name;
    RunSeries series;
    std::vector<double> setup_ms, draw_ms;
  };
  std::vector<View> views = {{"3d", {}, {}, {}}, {"om", {}, {}, {}}, {"composite", {}, {}, {}}};
  const auto argv = [&](const View& v) {
    return std::vector<std::string>{front, "snapshot", "--sample", "particles", "--width", "320", "--height", "240",
                                    "--view", v.name, "-o", (dir / (std::string(v.name) + ".png")).string()};
  };
  const std::string printed_path = (dir / "printed.json").string();
  run_measured(argv(views[0]));  // warm the page cache and Mesa's shader cache
  const int rounds = options.quick ? 1 : 7;
  for (int i = 0; i < rounds; ++i)
    for (auto& v : views) {
      v.series.runs.push_back(run_measured(argv(v), printed_path));
      v.setup_ms.push_back(printed(printed_path, "setup_ms"));
      v.draw_ms.push_back(printed(printed_path, "draw_ms"));
    }
  json::Value out;
  out["rounds"] = rounds;
  out["size"] = "320x240, sample particles 512x512";
  for (auto& v : views) {
    const std::string p = std::string("view_") + v.name;
    v.series.report(out, p);
    out[p + "_setup_ms_median"] = percentiles(v.setup_ms).median;
    out[p + "_draw_ms_median"] = percentiles(v.draw_ms).median;
  }
  out["goal_ms"] = 300;
  return out;
}

}  // namespace telenano::app
