#include "render/layout.hpp"

#include <algorithm>

namespace telenano::render {

CompositeLayout composite_layout(int width, int height) {
  constexpr int kGutter = 4;
  CompositeLayout l;
  const int right = std::clamp(int(0.45 * width), std::min(160, width / 2), width / 2);
  const int left = std::max(width - right - kGutter, 1);
  const int top = std::max((height - kGutter) / 2, 1);
  l.view3d = {0, 0, left, height};
  l.view2d = {left + kGutter, 0, std::max(right, 1), top};
  l.om = {left + kGutter, top + kGutter, std::max(right, 1), std::max(height - top - kGutter, 1)};
  return l;
}

void draw_composite(Renderer& renderer, int width, int height, const View3DSettings& view3d,
                    const View2DSettings& view2d, const core::Scene& scene) {
  const CompositeLayout l = composite_layout(width, height);
  renderer.begin_frame(width, height);
  renderer.draw_3d(l.view3d, view3d, scene);
  renderer.draw_2d(l.view2d, view2d, scene);
  renderer.draw_om(l.om);
}

}  // namespace telenano::render
