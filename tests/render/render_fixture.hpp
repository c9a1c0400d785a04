// Shared set-up of the render tests: one offscreen GL context (OSMesa under
// CI) and one renderer for the whole test program, and helpers to render a
// view into an image.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "app/edge/assets.hpp"
#include "physics/core/height_map.hpp"
#include "physics/core/scene.hpp"
#include "render/context.hpp"
#include "render/framebuffer.hpp"
#include "render/renderer.hpp"

namespace telenano::test {

struct Gl {
  std::unique_ptr<render::Context> context;
  std::unique_ptr<render::Renderer> renderer;
};

// Created on first use; the context stays current for the whole program.
inline Gl& gl() {
  static Gl g = [] {
    Gl x;
    x.context = render::create_headless_context();
    x.renderer = std::make_unique<render::Renderer>(render::RendererConfig{edge::shaders_dir(), ""});
    return x;
  }();
  return g;
}

inline core::Image render_3d(const core::HeightMap& map, const render::View3DSettings& s, int w, int h,
                               const core::Scene& scene = {}, render::TerrainDrawStats* stats = nullptr) {
  auto& r = *gl().renderer;
  r.set_height_map(map);
  render::Framebuffer fb(w, h, 0);
  fb.bind();
  r.begin_frame(w, h);
  const auto st = r.draw_3d({0, 0, w, h}, s, scene);
  if (stats) *stats = st;
  return fb.read_rgba();
}

inline core::Image render_2d(const core::HeightMap& map, const render::View2DSettings& s, int w, int h,
                               const core::Scene& scene = {}) {
  auto& r = *gl().renderer;
  r.set_height_map(map);
  render::Framebuffer fb(w, h, 0);
  fb.bind();
  r.begin_frame(w, h);
  r.draw_2d({0, 0, w, h}, s, scene);
  return fb.read_rgba();
}

// A 2-D view with nothing but the image, filling the viewport.
inline render::View2DSettings bare_2d() {
  render::View2DSettings s;
  s.margin_px = 0;
  s.scale_bar = false;
  s.color_bar = false;
  return s;
}

// A 3-D view on a flat, distinctive background without labels.
inline render::View3DSettings plain_3d() {
  render::View3DSettings s;
  s.gradient_background = false;
  s.background_bottom = {1.f, 0.f, 1.f};  // magenta: no lit surface colour is exactly this
  s.scale_bar = false;
  return s;
}

inline bool is_magenta(const std::uint8_t* p) { return p[0] == 255 && p[1] == 0 && p[2] == 255; }

}  // namespace telenano::test
