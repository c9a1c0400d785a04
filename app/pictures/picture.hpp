// Render the views offscreen into a PNG: what `telenano snapshot` and the
// demo's picture share (context, renderer, OM frame, tip meshes, layout).
#pragma once

#include <string>

#include "app/pictures/picture_scene.hpp"
#include "physics/core/json.hpp"
#include "render/context.hpp"

namespace telenano::app {

struct PictureOptions {
  std::string view = "3d";  // 3d | 2d | om | composite
  int width = 1280, height = 800;
  int msaa = 4;
  render::HeadlessBackend backend = render::HeadlessBackend::automatic;
};

// Draws and writes `out_png`. Returns {"renderer", "gl_version",
// "gl_context", "alpha_xy_per_m", "alpha_z_per_unit", "xy_range", "z_range",
// "triangles" (3d), "setup_ms", "draw_ms"}. Throws FileError when the PNG
// cannot be written, std::runtime_error when there is no GL.
json::Value render_picture(const SnapshotInputs& inputs, const SnapshotSettings& settings,
                           const PictureOptions& options, const std::string& out_png);

}  // namespace telenano::app
