// Benchmark `pick`: a click in the 3-D view finds the surface point under
// the pointer (render/pick.hpp) — on a 4096x4096 map as on a 1024x1024 one
// (--quick: 1024 and 256), the true surface of the particles sample, the
// default camera at 1280x800. Picks on a 32x20 grid of pixels over the
// viewport (hits and misses both, as a hovering pointer makes them), from
// the default camera and from a grazing one (elevation 12°, zoom 2.5: long
// rays over the surface); time per pick (the least of three tries), and the
// one-off cost of the pick surface per map. Goal (issue 12): <= 5 ms per
// pick on the 4096x4096 map.
#include <algorithm>

#include "app/bench/bench.hpp"
#include "app/bench/bench_maps.hpp"
#include "app/edge/assets.hpp"
#include "render/context.hpp"
#include "render/pick.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

json::Value bench_pick(const BenchOptions& options) {
  auto context = render::create_headless_context();
  constexpr int kWidth = 1280, kHeight = 800;
  json::Value out;
  out["width"] = kWidth;
  out["height"] = kHeight;
  for (const int n : {options.quick ? 256 : 1024, options.quick ? 1024 : 4096}) {
    const core::HeightMap map = particles_scan(n, true, 0.3e-9);
    render::Renderer renderer({edge::shaders_dir(), ""});
    renderer.set_height_map(map);
    const double t0 = now_s();
    const render::PickSurface surface(map);
    const double build_ms = (now_s() - t0) * 1e3;
    const core::Scene scene;
    const render::Viewport vp{0, 0, kWidth, kHeight};
    json::Value r;
    r["surface_build_ms"] = build_ms;
    for (const bool grazing : {false, true}) {
      render::View3DSettings s;
      if (grazing) s.camera.elevation_deg = 12, s.camera.zoom = 2.5;
      const render::SceneScale scale = renderer.scene_scale(s, scene);
      const render::CameraFrame frame = renderer.camera(vp, s, scene);
      std::vector<double> hit_ms, miss_ms;
      for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 32; ++i) {
          const Eigen::Vector2d px((i + 0.5) * kWidth / 32.0, (j + 0.5) * kHeight / 20.0);
          double best = 1e300;
          bool hit = false;
          for (int k = 0; k < 3; ++k) {  // the least of three: a pick preempted by other jobs is not its cost
            const double p0 = now_s();
            hit = render::pick_3d(surface, scale, frame, kWidth, kHeight, px).has_value();
            best = std::min(best, (now_s() - p0) * 1e3);
          }
          (hit ? hit_ms : miss_ms).push_back(best);
        }
      const Percentiles h = percentiles(hit_ms), m = percentiles(miss_ms);
      const std::string view = grazing ? "grazing_" : "default_";
      r[view + "hits"] = static_cast<long long>(hit_ms.size());
      r[view + "hit_ms_median"] = h.median;
      r[view + "hit_ms_p99"] = h.p99;
      r[view + "hit_ms_max"] = h.max;
      r[view + "miss_ms_max"] = m.max;
    }
    out["map_" + std::to_string(n)] = r;
  }
  out["goal_ms"] = 5;
  return out;
}

}  // namespace telenano::app
