// The Nano Visulator inside the app: the 3-D view, the 2-D view and the OM
// panel rendered by render::Renderer into one framebuffer texture, laid out
// by render::composite_layout (the same arithmetic `telenano snapshot --view
// composite` uses, so the app and the snapshot agree), and shown as one
// ImGui image. Mouse input on the image: the 3-D view orbits (left drag),
// pans (right drag) and zooms (wheel; double-click resets), and reports a
// left click without drag and the hovered point as picked surface points
// (with an "x, y, z" readout at the cursor); the 2-D view reports clicks
// and drags in sample metres (the owner decides what they mean: a tip
// position, a path, a profile).
//
// Redraws: the views are drawn into their texture only when something that
// changes the picture changed: the size, the scene (compared field by field,
// core::Scene's operator==), or the change counter, which every change of
// the views' settings, map or OM frame bumps (edit_3d(), edit_2d() and the
// setters below are the only ways to change them).
#pragma once

#include <imgui.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "physics/core/height_map.hpp"
#include "physics/core/image.hpp"
#include "physics/core/scene.hpp"
#include "render/layout.hpp"
#include "render/pick.hpp"
#include "render/renderer.hpp"
#include "render/texture_target.hpp"

namespace telenano::app::gui {

struct ViewInput2D {
  std::optional<Eigen::Vector2d> clicked_m;   // left click (no drag) on the map
  std::optional<Eigen::Vector2d> drag_m;      // while dragging: the current point
  bool drag_started = false, drag_ended = false;
  std::optional<Eigen::Vector2d> hover_m;     // under the mouse
  // The 3-D view: a left click without drag on the surface (the picked
  // point, render/pick.hpp) and the surface point under the mouse. x, y are
  // sample metres like the 2-D view's; a drag still orbits.
  std::optional<render::SurfacePick> clicked_3d, hover_3d;
  // The OM panel, in pixels of its frame (origin at the frame's top-left).
  std::optional<Eigen::Vector2d> om_click_px;        // left click (no drag)
  std::optional<Eigen::Vector2d> om_right_click_px;  // right click
  std::optional<Eigen::Vector2d> om_hover_px;
  std::optional<Eigen::Vector2d> om_drag_from_px, om_drag_px;  // a left drag: start, now
  bool om_drag_ended = false;
};

class ViewPanel {
 public:
  ViewPanel();  // needs a current GL context
  ~ViewPanel();

  // What the views show: the map (3-D and 2-D) and the OM panel's frame
  // (RGB; see app/vision/om_synthetic.hpp for a synthetic one).
  void set_map(const core::HeightMap& map, const core::Image& om_frame);
  bool has_map() const { return renderer_->has_height_map(); }
  // A new OM frame only (a live camera, the pushing mode's view).
  void set_om_frame(const core::Image& om_frame);
  // The tip and cantilever meshes that edit_3d().tip_model = mesh draws.
  void set_tip_meshes(const core::MeshData& tip, const core::MeshData& cantilever);
  bool has_tip_meshes() const { return renderer_->has_tip_meshes(); }
  const core::HeightMap& map_info() const { return renderer_->map_info(); }
  // Counts set_map() calls: a mode that set the map knows whether it still shows.
  std::uint64_t map_serial() const { return map_serial_; }

  // Render (when something changed) and show the views filling `size` at
  // the cursor. Returns the 2-D view's mouse input.
  ViewInput2D draw(ImVec2 size, const core::Scene& scene);

  // The settings, read freely; edit_3d() and edit_2d() hand them out for a
  // change (and bump the change counter: call them where a setting changes).
  const render::View3DSettings& view3d() const { return view3d_; }
  const render::View2DSettings& view2d() const { return view2d_; }
  render::View3DSettings& edit_3d() { return ++changes_, view3d_; }
  render::View2DSettings& edit_2d() { return ++changes_, view2d_; }
  // The OM panel in the large slot and the 3-D view in its place (the
  // pushing mode, where the OM panel is the touch panel).
  bool om_large() const { return om_large_; }
  void set_om_large(bool large);
  // The 2-D overlays a mode keeps in step with its own state every frame (a
  // line profile, mouse traces): the counter moves only when they differ.
  void set_profile(const std::optional<std::array<Eigen::Vector2d, 2>>& profile_m);
  void set_traces(const std::vector<std::vector<Eigen::Vector2d>>& traces_m);
  std::uint64_t changes() const { return changes_; }

  // Screen rectangles of the three panels (last draw), and where the tip's
  // ball is drawn in the 3-D view (screen pixels), for probes and overlays.
  ImVec4 rect_3d() const { return rect(layout_.view3d); }
  ImVec4 rect_2d() const { return rect(layout_.view2d); }
  ImVec4 rect_om() const { return rect(layout_.om); }
  // Where the OM frame lies inside its panel (screen), and its size in pixels.
  ImVec4 om_image_rect() const;
  int om_width() const { return om_width_; }
  int om_height() const { return om_height_; }
  std::optional<ImVec2> tip_pixel_3d() const { return tip_pixel_3d_; }
  std::optional<ImVec2> tip_pixel_2d() const { return tip_pixel_2d_; }
  double last_render_ms() const { return last_render_ms_; }
  std::uint64_t renders() const { return renders_; }
  const std::string& renderer_note() const { return renderer_->font_error(); }

 private:
  ImVec4 rect(const render::Viewport& v) const {
    return {origin_.x + float(v.x), origin_.y + float(v.y), origin_.x + float(v.x + v.width),
            origin_.y + float(v.y + v.height)};
  }
  std::unique_ptr<render::Renderer> renderer_;
  render::PickSurface pick_surface_;  // the drawn surface, for 3-D picks
  std::optional<render::SurfacePick> press_pick_3d_;  // picked where the left button went down
  render::OrbitCamera press_camera_;                  // the camera then (a click leaves it as it was)
  render::TextureTarget target_;
  render::View3DSettings view3d_;
  render::View2DSettings view2d_;
  bool om_large_ = false;
  render::CompositeLayout layout_{};
  ImVec2 origin_{0, 0};
  std::optional<ImVec2> tip_pixel_3d_, tip_pixel_2d_;
  // What the texture holds: drawn at this counter, size and scene.
  std::uint64_t changes_ = 1, drawn_changes_ = 0, map_serial_ = 0;
  int drawn_width_ = 0, drawn_height_ = 0;
  core::Scene drawn_scene_;
  double last_render_ms_ = 0;
  std::uint64_t renders_ = 0;
  bool dragging_2d_ = false, dragging_3d_ = false, dragging_om_ = false;
  std::optional<Eigen::Vector2d> om_drag_from_;
  int om_width_ = 0, om_height_ = 0;
};

}  // namespace telenano::app::gui
