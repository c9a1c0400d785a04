#include "app/pictures/picture.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>

#include "app/edge/assets.hpp"
#include "app/edge/mesh_loader.hpp"
#include "app/edge/png_file.hpp"
#include "app/vision/om_synthetic.hpp"
#include "physics/core/error.hpp"
#include "render/framebuffer.hpp"
#include "render/gl.hpp"
#include "render/layout.hpp"
#include "render/renderer.hpp"

namespace telenano::app {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

const char* picture_view_name(PictureView view) {
  switch (view) {
    case PictureView::view2d: return "2d";
    case PictureView::om: return "om";
    case PictureView::composite: return "composite";
    case PictureView::view3d: break;
  }
  return "3d";
}

std::optional<PictureView> parse_picture_view(const std::string& name) {
  for (PictureView v : {PictureView::view3d, PictureView::view2d, PictureView::om, PictureView::composite})
    if (name == picture_view_name(v)) return v;
  return std::nullopt;
}

json::Value render_picture(const PictureInputs& in, const PictureSettings& settings, const PictureOptions& o,
                           const std::string& out_png) {
  const std::filesystem::path parent = std::filesystem::path(out_png).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw FileError(out_png, "the folder " + parent.string() + " does not exist");
  // GL, the renderer and what it shows.
  const auto t_setup = std::chrono::steady_clock::now();
  auto context = render::create_headless_context(o.backend);
  render::Renderer renderer({edge::shaders_dir(), ""});
  if (!renderer.font_error().empty()) std::cerr << "telenano: no text in the picture (" << renderer.font_error() << ")\n";
  if (settings.view3d.tip_model == render::TipModel::mesh) {
    const edge::TipMeshes meshes = edge::load_tip_meshes();
    renderer.set_tip_meshes(meshes.tip, meshes.cantilever);
  }
  renderer.set_height_map(in.map);
  if (o.view == PictureView::om || o.view == PictureView::composite) {
    vision::OmOptions om;
    if (in.scene.tip) om.tip_m = in.scene.tip->apex_m.head<2>();
    renderer.set_om_frame(vision::synthesize_om_image(in.om_surface, in.scene.particles, om), core::PixelOrder::rgb);
  }
  const double setup_ms = ms_since(t_setup);

  // Draw and read back.
  const auto t_draw = std::chrono::steady_clock::now();
  render::Framebuffer target(o.width, o.height, o.msaa);
  target.bind();
  render::TerrainDrawStats stats;
  const render::Viewport all{0, 0, o.width, o.height};
  if (o.view == PictureView::composite) {
    render::draw_composite(renderer, o.width, o.height, settings.view3d, settings.view2d, in.scene);
  } else {
    renderer.begin_frame(o.width, o.height);
    if (o.view == PictureView::view3d) stats = renderer.draw_3d(all, settings.view3d, in.scene);
    if (o.view == PictureView::view2d) renderer.draw_2d(all, settings.view2d, in.scene);
    if (o.view == PictureView::om) renderer.draw_om(all);
  }
  const core::Image image = target.read_rgba();
  const double draw_ms = ms_since(t_draw);
  edge::write_png(image, out_png);

  const render::SceneScale scale = renderer.scene_scale(settings.view3d, in.scene);
  json::Value out;
  out["renderer"] = render::gl_renderer();
  out["gl_version"] = render::gl_version();
  out["gl_context"] = context->backend();
  out["alpha_xy_per_m"] = scale.alpha_xy;
  out["alpha_z_per_unit"] = scale.alpha_z;
  out["xy_range"] = scale.xy_range;
  out["z_range"] = scale.z_range;
  if (o.view == PictureView::view3d) out["triangles"] = static_cast<long long>(stats.triangles);
  out["setup_ms"] = setup_ms;
  out["draw_ms"] = draw_ms;
  return out;
}

}  // namespace telenano::app
