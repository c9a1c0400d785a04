// The composite layout the desktop app and `telenano snapshot --view
// composite` share: the 3-D view large on the left, the 2-D view and the OM
// panel stacked on the right (Fig. 6.20 shows 3-D above 2-D; the OM image is
// the operator's third view, Sec. 4.1). Pure arithmetic, no GL.
#pragma once

#include "physics/core/scene.hpp"
#include "render/renderer.hpp"

namespace telenano::render {

struct CompositeLayout {
  Viewport view3d, view2d, om;
};

// Rectangles for a target of width x height pixels. The right column is
// 45 % of the width (at least 160 px); a 4 px gutter separates the panels.
CompositeLayout composite_layout(int width, int height);

// begin_frame + the three views in their rectangles.
void draw_composite(Renderer& renderer, int width, int height, const View3DSettings& view3d,
                    const View2DSettings& view2d, const core::Scene& scene);

}  // namespace telenano::render
