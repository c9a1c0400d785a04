// Render the views offscreen into a PNG: what `telenano snapshot` and the
// demo's picture share (context, renderer, OM frame, tip meshes, layout).
#pragma once

#include <optional>
#include <string>

#include "app/pictures/picture_scene.hpp"
#include "physics/core/json.hpp"
#include "render/context.hpp"

namespace telenano::app {

// What a picture shows: one view, or the three laid out as the app lays them.
enum class PictureView { view3d, view2d, om, composite };
// "3d", "2d", "om", "composite" (the --view names).
const char* picture_view_name(PictureView view);
std::optional<PictureView> parse_picture_view(const std::string& name);

struct PictureOptions {
  PictureView view = PictureView::view3d;
  int width = 1280, height = 800;
  int msaa = 4;
  render::HeadlessBackend backend = render::HeadlessBackend::automatic;
};

// Draws and writes `out_png`. Returns {"renderer", "gl_version",
// "gl_context", "alpha_xy_per_m", "alpha_z_per_unit", "xy_range", "z_range",
// "triangles" (3d), "setup_ms", "draw_ms"}. Throws FileError when the PNG
// cannot be written, std::runtime_error when there is no GL.
json::Value render_picture(const PictureInputs& inputs, const PictureSettings& settings,
                           const PictureOptions& options, const std::string& out_png);

}  // namespace telenano::app
