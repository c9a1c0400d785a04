// Benchmark: reading and writing height-map files. A 4096x4096 map (134 MB
// of doubles) is written to a temporary folder as .gwy and .gsf and read
// back; 1024x1024 for the text matrix and the 16-bit PNG (text is ~15 bytes
// a sample). --quick uses 1024x1024 for all.
#include <stdlib.h>

#include <cmath>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "app/bench/bench.hpp"
#include "app/edge/image_io.hpp"
#include "physics/core/error.hpp"
#include "physics/io/gsf.hpp"
#include "physics/io/gwy.hpp"
#include "physics/io/text_matrix.hpp"

namespace telenano::app {

namespace {

core::HeightMap bench_map(int n) {
  core::HeightMap m(n, n, 10e-6, 10e-6);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) m.at(c, r) = 1e-8 * std::sin(0.01 * c) * std::cos(0.013 * r) + 1e-12 * ((c * 7 + r * 13) % 101);
  return m;
}

// Median write and read times (s) and the read rate (MB/s of file).
template <class Write, class Read>
void time_format(json::Value& out, const std::string& name, int reps, const std::string& path, Write write, Read read) {
  std::vector<double> write_s, read_s;
  for (int i = 0; i < reps; ++i) {
    double t0 = now_s();
    write(path);
    write_s.push_back(now_s() - t0);
    t0 = now_s();
    const core::AfmFile file = read(path);
    read_s.push_back(now_s() - t0);
    do_not_optimize(file.channels.at(0).data[0]);
  }
  const double mb = double(std::filesystem::file_size(path)) / 1e6;
  out[name + "_file_MB"] = mb;
  out[name + "_write_median_s"] = percentiles(write_s).median;
  out[name + "_read_median_s"] = percentiles(read_s).median;
  out[name + "_read_MB_per_s"] = mb / percentiles(read_s).median;
  std::filesystem::remove(path);
}

}  // namespace

json::Value bench_io(const BenchOptions& options) {
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) throw FileError("$TMPDIR", "no usable temporary folder: " + ec.message());
  std::string tmpl = (tmp / "telenano-bench-XXXXXX").string();
  if (!mkdtemp(tmpl.data()))
    throw FileError(tmpl, std::string("cannot create a temporary folder: ") + std::strerror(errno));
  const std::filesystem::path dir = tmpl;
  const int big = options.quick ? 1024 : 4096;
  const int reps = options.quick ? 1 : 5;
  json::Value out;
  try {
    const core::HeightMap large = bench_map(big);
    const core::HeightMap small = bench_map(1024);
    out["gwy_gsf_pixels"] = std::to_string(big) + "x" + std::to_string(big);
    out["txt_png_pixels"] = "1024x1024";
    time_format(out, "gwy", reps, (dir / "m.gwy").string(), [&](const std::string& p) { io::write_gwy(large, p); },
                [](const std::string& p) { return io::read_gwy(p); });
    time_format(out, "gsf", reps, (dir / "m.gsf").string(), [&](const std::string& p) { io::write_gsf(large, p); },
                [](const std::string& p) { return io::read_gsf(p); });
    time_format(out, "txt", options.quick ? 1 : 3, (dir / "m.txt").string(),
                [&](const std::string& p) { io::write_text_matrix(small, p); },
                [](const std::string& p) { return io::read_text_matrix(p); });
    time_format(out, "png", options.quick ? 1 : 3, (dir / "m.png").string(),
                [&](const std::string& p) { edge::write_image(small, p); },
                [](const std::string& p) { return edge::read_image(p); });
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace telenano::app
