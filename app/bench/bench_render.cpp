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
#include "app/bench/bench_maps.hpp"
#include "app/edge/assets.hpp"
#include "render/context.hpp"
#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

namespace {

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
  out["contact_scan_1024"] = compare(renderer, fb, particles_scan(1024, false, 0.3e-9), reps);
  if (!options.quick) out["true_surface_1024_noise_1nm"] = compare(renderer, fb, particles_scan(1024, true, 1e-9), reps);
  // A 4096² map loads (normalization, textures, LOD tables) and draws.
  const core::HeightMap big = particles_scan(options.quick ? 2048 : 4096, true, 0.3e-9);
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

namespace telenano::app {

// Benchmark `render-large`: does the level of detail's cost follow the
// screen, not the map? The same sample at 1024x1024 and 4096x4096
// (--quick: 512 and 1024), as a contact-mode scan and as its true surface
// (vertical flanks), drawn at 1280x800 with the view's defaults, the two
// sizes taking turns frame by frame (one renderer each) so that load on a
// shared machine falls on both alike. Goal (issue 12): the large frame
// <= 1.3x the small one. The pixel bound against the naive mesh is bench
// render's (1024x1024; the naive mesh stops at 2048x2048).
json::Value bench_render_large(const BenchOptions& options) {
  auto context = render::create_headless_context();
  constexpr int kWidth = 1280, kHeight = 800;
  render::Framebuffer fb(kWidth, kHeight, 0);
  const int small = options.quick ? 512 : 1024, large = options.quick ? 1024 : 4096;
  const int reps = options.quick ? 2 : 7;
  json::Value out;
  out["renderer"] = render::gl_renderer();
  out["width"] = kWidth;
  out["height"] = kHeight;
  out["small_pixels"] = small;
  out["large_pixels"] = large;
  for (const bool true_surface : {false, true}) {
    render::Renderer a({edge::shaders_dir(), ""}), b({edge::shaders_dir(), ""});
    a.set_height_map(particles_scan(small, true_surface, 0.3e-9));
    b.set_height_map(particles_scan(large, true_surface, 0.3e-9));
    const render::View3DSettings s;
    std::vector<double> ms_a, ms_b, cpu_a, cpu_b;
    Timed ta, tb;
    for (int i = 0; i < reps; ++i) {
      ta = time_frames(a, fb, s, 1);
      tb = time_frames(b, fb, s, 1);
      ms_a.push_back(ta.median_ms), cpu_a.push_back(ta.cpu_median_ms);
      ms_b.push_back(tb.median_ms), cpu_b.push_back(tb.cpu_median_ms);
    }
    json::Value r;
    r["small_ms_median"] = percentiles(ms_a).median;
    r["large_ms_median"] = percentiles(ms_b).median;
    r["large_over_small"] = percentiles(ms_b).median / std::max(percentiles(ms_a).median, 1e-9);
    r["small_cpu_ms_median"] = percentiles(cpu_a).median;
    r["large_cpu_ms_median"] = percentiles(cpu_b).median;
    r["large_over_small_cpu"] = percentiles(cpu_b).median / std::max(percentiles(cpu_a).median, 1e-9);
    r["small_patches"] = ta.stats.patches;
    r["large_patches"] = tb.stats.patches;
    r["small_triangles"] = static_cast<long long>(ta.stats.triangles);
    r["large_triangles"] = static_cast<long long>(tb.stats.triangles);
    out[true_surface ? "true_surface" : "contact_scan"] = r;
  }
  out["goal_large_over_small"] = 1.3;
  return out;
}

}  // namespace telenano::app
