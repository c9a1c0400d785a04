// Benchmark `convert`: `telenano convert` of a 4096x4096 .gsf (64 MB of
// float32) to .gwy (134 MB of doubles) against, in the same run and taking
// turns round by round, Gwyddion's `--convert-to-gwy` of the same file and
// copying the bytes with cp (the input, then telenano's output: reading
// the one and writing the other is the floor of any conversion). telenano
// writes durably (temporary file, fsync, rename) while cp does not, so the
// fsync of a file of the output's size is timed apart. Peak memory is the
// maximum resident set of one more run of each. Every program runs with the
// environment a shell gives it (PlainEnvironment: not the huge-page malloc
// tunable this sibling has). --quick uses 512x512.
// Goals (issue 12): >= 5x faster than Gwyddion, <= 4x cp, peak memory
// <= 1.5x (input + output).
#include <fcntl.h>
#include <unistd.h>

#include <cmath>

#include "app/bench/bench.hpp"
#include "app/bench/bench_process.hpp"
#include "physics/io/gsf.hpp"

namespace telenano::app {

namespace {

// Opens `path` and fsyncs it; seconds (the cost of making a fresh file durable).
double fsync_s(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return NAN;
  const double t0 = now_s();
  ::fsync(fd);
  const double t = now_s() - t0;
  ::close(fd);
  return t;
}

}  // namespace

json::Value bench_convert(const BenchOptions& options) {
  const int n = options.quick ? 512 : 4096;
  const ScratchDir dir("telenano-bench-convert");
  const std::string in = (dir / "in.gsf").string(), out = (dir / "out.gwy").string();
  const std::string gwy_out = (dir / "gwyddion.gwy").string();
  const std::string in_copy = (dir / "in-copy.gsf").string(), out_copy = (dir / "out-copy.gwy").string();
  {
    core::HeightMap m(n, n, 10e-6, 10e-6);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) m.at(c, r) = 1e-8 * std::sin(0.01 * c) * std::cos(0.013 * r) + 1e-12 * ((c * 7 + r * 13) % 101);
    io::write_gsf(m, in);
  }
  const PlainEnvironment plain;  // every program as a shell starts it
  const std::string front = sibling_path("telenano"), gwyddion = program_in_path("gwyddion");
  const int rounds = options.quick ? 1 : 5;
  RunSeries telenano, gwyd, cp;
  std::vector<double> fsync_ms;
  const auto fresh = [](const std::string& p) { std::filesystem::remove(p); };
  run_measured({front, "convert", in, out});  // warm the page cache
  for (int i = 0; i < rounds; ++i) {
    fresh(out);
    telenano.runs.push_back(run_measured({front, "convert", in, out}));
    if (!gwyddion.empty()) {
      fresh(gwy_out);
      gwyd.runs.push_back(run_measured({gwyddion, "--convert-to-gwy=" + gwy_out, in}));
    }
    fresh(in_copy);
    fresh(out_copy);
    const ProcessRun a = run_measured({"cp", in, in_copy}), b = run_measured({"cp", out, out_copy});
    cp.runs.push_back({a.wall_s + b.wall_s, a.cpu_s + b.cpu_s, a.exit_code == 0 && b.exit_code == 0 ? 0 : -1});
    fsync_ms.push_back(1e3 * fsync_s(out_copy));
  }
  fresh(out);
  const double telenano_peak_MB = peak_memory_MB({front, "convert", in, out});
  const double gwyddion_peak_MB = gwyddion.empty() ? NAN : peak_memory_MB({gwyddion, "--convert-to-gwy=" + gwy_out, in});
  const double in_MB = double(std::filesystem::file_size(in)) / 1e6;
  const double out_MB = double(std::filesystem::file_size(out)) / 1e6;

  json::Value o;
  o["pixels"] = std::to_string(n) + "x" + std::to_string(n);
  o["input_MB"] = in_MB;
  o["output_MB"] = out_MB;
  o["rounds"] = rounds;
  telenano.report(o, "telenano");
  cp.report(o, "cp_input_and_output");
  o["fsync_output_ms_median"] = percentiles(fsync_ms).median;
  const double t = telenano.wall_ms_median(), c = cp.wall_ms_median();
  o["telenano_over_cp"] = t / c;
  o["telenano_over_cp_plus_fsync"] = t / (c + percentiles(fsync_ms).median);
  o["telenano_peak_memory_MB"] = telenano_peak_MB;
  o["telenano_peak_over_input_plus_output"] = telenano_peak_MB / (in_MB + out_MB);
  if (gwyddion.empty()) {
    o["gwyddion"] = "not installed (Debian package gwyddion): no anchor";
  } else {
    gwyd.report(o, "gwyddion");
    o["gwyddion_peak_memory_MB"] = gwyddion_peak_MB;
    o["gwyddion_over_telenano"] = gwyd.wall_ms_median() / t;
  }
  o["environment"] = "as from a shell (no glibc.malloc.hugetlb for any program)";
  o["goals"] = "gwyddion_over_telenano >= 5, telenano_over_cp <= 4, telenano_peak_over_input_plus_output <= 1.5";
  return o;
}

}  // namespace telenano::app
