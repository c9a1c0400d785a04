// Benchmark: the 3-D view at 1280x800 on whatever offscreen GL there is
// (llvmpipe in CI): the level-of-detail terrain against the naive
// full-resolution mesh on the same 1024x1024 map in the same run, the share
// of pixels that differ by more than 8/255 between the two, and a 4096x4096
// map's load (upload and LOD tables) and draw times. Frame times are wall
// clock (the requirement) and CPU time of the process (llvmpipe's threads
// included), which other jobs on a shared machine disturb less.
#include <algorithm>
#include <cmath>
#include <sys/resource.h>

#include "app/bench/bench.hpp"
#include "app/edge/assets.hpp"
#include "physics/imaging/afm_imaging.hpp"
#include "physics/imaging/virtual_sample.hpp"
#include "render/context.hpp"
#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

namespace {

// A realistic large scan: the default particles sample (radii 1, 0.5 and
// 0.242 µm on 10 µm) imaged in contact mode by a 30 nm tip, with 0.3 nm of
// scan noise, or its true surface (vertical particle flanks: the hard case).
core::HeightMap bench_map(int pixels, bool true_surface, double noise_m) {
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xres = spec.yres = pixels;
  const physics::VirtualSample sample = physics::make_sample(spec);
  physics::ScanOptions scan;
  scan.mode = true_surface ? physics::ScanMode::true_surface : physics::ScanMode::contact;
  scan.noise_m = noise_m;
  return physics::simulate_scan(sample, scan);
}

// CPU seconds of this process, llvmpipe's rendering threads included: less
// sensitive than the wall clock to other jobs on a shared machine.
double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Timed {
  double median_ms = 0;
  double cpu_median_ms = 0;
  render::TerrainDrawStats stats;
  core::Image image;
};

Timed time_frames(render::Renderer& r, render::Framebuffer& fb, const render::View3DSettings& s, int reps) {
  Timed t;
  std::vector<double> ms, cpu_ms;
  const core::Scene scene;
  for (int i = 0; i < reps + 1; ++i) {  // the first frame compiles shaders: not counted
    fb.bind();
    const double t0 = now_s(), c0 = cpu_s();
    r.begin_frame(fb.width(), fb.height());
    t.stats = r.draw_3d({0, 0, fb.width(), fb.height()}, s, scene);
    glFinish();
    if (i > 0) {
      ms.push_back((now_s() - t0) * 1e3);
      cpu_ms.push_back((cpu_s() - c0) * 1e3);
    }
  }
  t.median_ms = percentiles(ms).median;
  t.cpu_median_ms = percentiles(cpu_ms).median;
  t.image = fb.read_rgba();
  return t;
}

json::Value compare(render::Renderer& r, render::Framebuffer& fb, const core::HeightMap& map, int reps) {
  r.set_height_map(map);
  render::View3DSettings s;
  s.scale_bar = false;
  s.lod = false;
  const Timed naive = time_frames(r, fb, s, reps);
  s.lod = true;
  const Timed lod = time_frames(r, fb, s, reps);
  json::Value out;
  out["naive_ms_median"] = naive.median_ms;
  out["lod_ms_median"] = lod.median_ms;
  out["speedup"] = naive.median_ms / std::max(lod.median_ms, 1e-9);
  out["naive_cpu_ms_median"] = naive.cpu_median_ms;
  out["lod_cpu_ms_median"] = lod.cpu_median_ms;
  out["cpu_speedup"] = naive.cpu_median_ms / std::max(lod.cpu_median_ms, 1e-9);
  out["pixels_differing_over_8_fraction"] = core::fraction_differing(naive.image, lod.image, 8);
  out["naive_triangles"] = static_cast<long long>(naive.stats.triangles);
  out["lod_triangles"] = static_cast<long long>(lod.stats.triangles);
  out["lod_patches"] = lod.stats.patches;
  return out;
}

}  // namespace

json::Value bench_render(const BenchOptions& options) {
  auto context = render::create_headless_context();
  render::Renderer renderer({edge::shaders_dir(), ""});
  constexpr int kWidth = 1280, kHeight = 800;
  render::Framebuffer fb(kWidth, kHeight, 0);
  const int reps = options.quick ? 1 : 5;
  json::Value out;
  out["renderer"] = render::gl_renderer();
  out["gl_context"] = context->backend();
  out["width"] = kWidth;
  out["height"] = kHeight;
  out["map_pixels"] = 1024;
  // The requirement: a 1024² map, LOD against the naive mesh in one run.
  out["contact_scan_1024"] = compare(renderer, fb, bench_map(1024, false, 0.3e-9), reps);
  if (!options.quick) out["true_surface_1024_noise_1nm"] = compare(renderer, fb, bench_map(1024, true, 1e-9), reps);
  // A 4096² map loads (normalization, textures, LOD tables) and draws.
  const core::HeightMap big = bench_map(options.quick ? 2048 : 4096, true, 0.3e-9);
  double t0 = now_s();
  renderer.set_height_map(big);
  glFinish();
  out["large_map_pixels"] = big.xres;
  out["large_map_load_ms"] = (now_s() - t0) * 1e3;
  render::View3DSettings s;
  const Timed large = time_frames(renderer, fb, s, options.quick ? 1 : 3);
  out["large_map_draw_ms_median"] = large.median_ms;
  out["large_map_triangles"] = static_cast<long long>(large.stats.triangles);
  return out;
}

}  // namespace telenano::app
