// Benchmark `startup`: how long a command takes that does almost nothing,
// i.e. what every script loop and test pays: `telenano info` of an 8x8 .gsf
// and `telenano --help`, against Gwyddion converting the same file
// (`gwyddion --convert-to-gwy`) and identifying it, in the same run. The
// commands take turns round by round so that load on a shared machine falls
// on all of them alike. Also the shared libraries the front maps
// (LD_TRACE_LOADED_OBJECTS, what ldd prints) and the peak memory of info.
// Goal (issue 12): info and --help <= 30 ms median and <= 1/3 of Gwyddion's
// conversion.
#include <fstream>

#include "app/bench/bench.hpp"
#include "app/bench/bench_process.hpp"
#include "physics/io/gsf.hpp"

namespace telenano::app {

namespace {

int count_lines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

}  // namespace

json::Value bench_startup(const BenchOptions& options) {
  const ScratchDir dir("telenano-bench-startup");
  const std::string small = (dir / "small.gsf").string();
  core::HeightMap m(8, 8, 1e-6, 1e-6);
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = 1e-9 * double(i % 5);
  io::write_gsf(m, small);
  const std::string front = sibling_path("telenano"), gwyddion = program_in_path("gwyddion");
  const std::string gwy_out = "--convert-to-gwy=" + (dir / "gwyddion.gwy").string();

  struct Contender {
    const char* name;
    std::vector<std::string> argv;
    RunSeries series;
  };
  std::vector<Contender> contenders = {{"info", {front, "info", small}, {}},
                                       {"help", {front, "--help"}, {}}};
  if (!gwyddion.empty()) {
    contenders.push_back({"gwyddion_convert", {gwyddion, gwy_out, small}, {}});
    contenders.push_back({"gwyddion_identify", {gwyddion, "--identify", small}, {}});
  }
  const int rounds = options.quick ? 3 : 21;
  for (auto& c : contenders) run_measured(c.argv);  // warm the page cache
  for (int i = 0; i < rounds; ++i)
    for (auto& c : contenders) c.series.runs.push_back(run_measured(c.argv));

  json::Value out;
  out["rounds"] = rounds;
  for (const auto& c : contenders) c.series.report(out, c.name);
  const std::string libs = (dir / "libs.txt").string();
  run_measured({front, "--help"}, libs, {"LD_TRACE_LOADED_OBJECTS=1"});
  out["front_shared_libraries"] = count_lines(libs);
  out["info_peak_memory_MB"] = peak_memory_MB(contenders[0].argv);
  out["goal_ms"] = 30;
  if (gwyddion.empty()) {
    out["gwyddion"] = "not installed (Debian package gwyddion): no anchor";
  } else {
    const double anchor = contenders[2].series.wall_ms_median();
    out["info_over_gwyddion_convert"] = contenders[0].series.wall_ms_median() / anchor;
    out["help_over_gwyddion_convert"] = contenders[1].series.wall_ms_median() / anchor;
    out["goal_ratio"] = 1.0 / 3.0;
  }
  return out;
}

}  // namespace telenano::app
