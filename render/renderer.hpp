// The Nano Visulator's renderer: one object per GL context that draws the
// 3-D view (Sec. 4.1, Eq. 4.1-4.3), the 2-D view and the OM panel into
// rectangles of whatever framebuffer is bound (an offscreen Framebuffer, a
// GLFW window, an ImGui texture). It holds GPU copies of the height map, the
// OM frame and the tip meshes; the live state comes in per frame as a
// core::Scene. It computes no physics.
//
//   render::Renderer r({edge::shaders_dir()});
//   r.set_height_map(map);
//   r.begin_frame(w, h);
//   r.draw_3d({0, 0, w, h}, view3d, scene);
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "physics/core/height_map.hpp"
#include "physics/core/image.hpp"
#include "physics/core/no_copy.hpp"
#include "physics/core/scene.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/mesh.hpp"
#include "render/scene_scale.hpp"
#include "render/terrain.hpp"

namespace telenano::render {

class Font;
class Overlay;
class Program;

struct RendererConfig {
  std::string shaders_dir;   // GLSL sources (edge::shaders_dir())
  std::string font_path;     // TrueType file; empty: default_font_path(); unreadable: no text (see font_error())
};

// A rectangle of the render target in pixels, origin at its top-left corner.
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
};

// How the live tip is drawn: a ball with the tip's apex radius under the
// same scaling as the surface (so an ellipsoid when z is exaggerated), an
// enlarged round ball that stays visible, or the tip + cantilever meshes.
enum class TipScale { true_scale, enlarged };
enum class TipModel { sphere, mesh };

struct View3DSettings {
  double xy_range = kReferenceXyRange;  // Eq. 4.2
  double z_range = kDefaultZRange;  // Eq. 4.3
  Colormap colormap = Colormap::gold;
  OrbitCamera camera;
  bool axes = false;
  bool scale_bar = true;
  bool walls = true;                 // the sides of the block
  bool gradient_background = true;   // otherwise flat `background_bottom`
  Eigen::Vector3f background_top{0.30f, 0.35f, 0.42f};
  Eigen::Vector3f background_bottom{0.035f, 0.04f, 0.05f};
  TipScale tip_scale = TipScale::enlarged;
  TipModel tip_model = TipModel::sphere;
  bool show_particles = true;          // scene particles as spheres (off when the map already shows them)
  double enlarged_tip_radius = 0.035;  // reference units (render/scene_scale.hpp)
  bool lod = true;                     // false: the naive full-resolution mesh
  double max_error_px = 2.0;           // LOD: largest projected vertical error
  int march_nodes = 48;                // LOD: nodes of the maximum pyramid the ray march visits at most
  float trail_width_px = 3.f;
};

struct View2DSettings {
  Colormap colormap = Colormap::gray;
  bool scale_bar = true;
  bool color_bar = true;
  int margin_px = 12;
  bool show_tip = true;
  bool show_particles = true;
  bool show_trail = true;
  // Line-profile overlay between two points (x, y in metres).
  std::optional<std::array<Eigen::Vector2d, 2>> profile_m;
  // Mouse traces (Fig. 6.20), each a polyline in metres.
  std::vector<std::vector<Eigen::Vector2d>> traces_m;
};

// The radius [graphics units] of the tip's ball in the 3-D view when it is
// drawn enlarged (TipScale::enlarged): `enlarged_tip_radius` reference
// units, or the tip's own radius under α_xy when that is larger.
double enlarged_tip_radius(const View3DSettings& settings, const SceneScale& scale, const core::TipState& tip);

struct PixelRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
};

class Renderer : core::NoCopy {
 public:
  explicit Renderer(const RendererConfig& config);
  ~Renderer();

  // The map both views show (normalized on upload, Eq. 4.1).
  void set_height_map(const core::HeightMap& map);
  bool has_height_map() const { return has_map_; }
  // An 8-bit 3-channel video frame for the OM panel.
  void set_om_frame(const core::Image& frame, core::PixelOrder order);
  bool has_om_frame() const { return om_width_ > 0; }
  // Tip and cantilever meshes in metres, apex at the origin, z up.
  void set_tip_meshes(const core::MeshData& tip, const core::MeshData& cantilever);
  bool has_tip_meshes() const { return tip_mesh_ != nullptr; }

  // Start a frame on the bound framebuffer of this size: clears it.
  void begin_frame(int target_width, int target_height);
  TerrainDrawStats draw_3d(const Viewport& viewport, const View3DSettings& settings, const core::Scene& scene);
  void draw_2d(const Viewport& viewport, const View2DSettings& settings, const core::Scene& scene);
  void draw_om(const Viewport& viewport);

  // Geometry the app needs for interaction (and tests for checks).
  // With the scene's particles (when drawn) inside Δz of Eq. 4.3.
  SceneScale scene_scale(const View3DSettings& settings, const core::Scene& scene = core::Scene{}) const;
  CameraFrame camera(const Viewport& viewport, const View3DSettings& settings,
                     const core::Scene& scene = core::Scene{}) const;
  // Where the map's image lies in the 2-D view.
  PixelRect image_rect_2d(const Viewport& viewport, const View2DSettings& settings) const;
  // Target pixel -> sample coordinates (x, y in metres); nullopt off the image.
  std::optional<Eigen::Vector2d> pick_2d(const Viewport& viewport, const View2DSettings& settings,
                                         const Eigen::Vector2d& pixel) const;
  double map_aspect() const;  // physical width / height (1 without a map)
  double om_aspect() const;   // frame width / height (4:3 without a frame)
  const core::HeightMap& map_info() const { return map_info_; }  // sizes and units, no data
  // Why there is no text ("" when the font loaded).
  const std::string& font_error() const { return font_error_; }

 private:
  void set_panel(const Viewport& viewport);
  void draw_background(const View3DSettings& settings);
  void draw_objects(const CameraFrame& frame, const SceneScale& scale, const View3DSettings& settings,
                    const core::Scene& scene);
  void draw_trail(const CameraFrame& frame, const SceneScale& scale, const core::Scene& scene, float width_px,
                  const Viewport& viewport);
  void draw_3d_labels(const Viewport& viewport, const CameraFrame& frame, const SceneScale& scale,
                      const View3DSettings& settings);
  void draw_scale_bar_2d(const PixelRect& image, float size_px);
  void draw_color_bar_2d(const PixelRect& image, const View2DSettings& settings, const Viewport& viewport);
  void upload_colormap(Colormap map);

  std::string shaders_dir_;
  std::unique_ptr<Program> terrain_program_, mesh_program_, color3d_program_, background_program_, image_program_;
  std::unique_ptr<Font> font_;
  std::string font_error_;
  std::unique_ptr<Overlay> overlay_;
  std::unique_ptr<Terrain> terrain_;
  std::unique_ptr<GpuMesh> sphere_, tip_mesh_, cantilever_mesh_;
  GLuint colormap_texture_ = 0, om_texture_ = 0, empty_vao_ = 0, ribbon_vao_ = 0, ribbon_vbo_ = 0;
  GLuint surface_sampler_ = 0, image_sampler_ = 0;
  std::optional<Colormap> uploaded_colormap_;
  int om_width_ = 0, om_height_ = 0;
  bool has_map_ = false;
  core::HeightMap map_info_;  // the map without its samples
  HeightRange range_;
  static constexpr int kContentBlocks = 6;
  std::vector<float> content_zmin_, content_zmax_;  // per block, normalized
  int target_width_ = 1, target_height_ = 1;
};

}  // namespace telenano::render
