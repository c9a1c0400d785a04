#include "app/gui/views.hpp"

#include "render/gl.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include "app/edge/assets.hpp"
#include "physics/core/si_format.hpp"
#include "render/camera.hpp"

namespace telenano::app::gui {

// [SECTION] ViewPanel --------------------------------------------------------------

ViewPanel::ViewPanel() : renderer_(std::make_unique<render::Renderer>(render::RendererConfig{edge::shaders_dir(), ""})) {
  view3d_.colormap = render::Colormap::gold;
  view3d_.enlarged_tip_radius = 0.05;  // a ball that stays visible over a whole map
  view2d_.colormap = render::Colormap::gray;
}

ViewPanel::~ViewPanel() = default;

void ViewPanel::set_map(const core::HeightMap& map, const core::Image& om_frame) {
  renderer_->set_height_map(map);
  pick_surface_ = render::PickSurface(map);
  if (!om_frame.empty()) set_om_frame(om_frame);
  ++map_serial_, ++changes_;
}

void ViewPanel::set_om_frame(const core::Image& om_frame) {
  if (om_frame.empty()) return;
  renderer_->set_om_frame(om_frame, core::PixelOrder::rgb);
  om_width_ = om_frame.width, om_height_ = om_frame.height;
  ++changes_;
}

void ViewPanel::set_tip_meshes(const core::MeshData& tip, const core::MeshData& cantilever) {
  renderer_->set_tip_meshes(tip, cantilever);
  ++changes_;
}

void ViewPanel::set_om_large(bool large) {
  if (large != om_large_) om_large_ = large, ++changes_;
}

void ViewPanel::set_profile(const std::optional<std::array<Eigen::Vector2d, 2>>& profile_m) {
  if (profile_m != view2d_.profile_m) edit_2d().profile_m = profile_m;
}

void ViewPanel::set_traces(const std::vector<std::vector<Eigen::Vector2d>>& traces_m) {
  if (traces_m != view2d_.traces_m) edit_2d().traces_m = traces_m;
}

ImVec4 ViewPanel::om_image_rect() const {
  // As the renderer fits the frame into its panel (centred, aspect kept).
  const ImVec4 r = rect_om();
  const double w = r.z - r.x, h = r.w - r.y;
  const double aspect = om_height_ > 0 ? double(om_width_) / om_height_ : 4.0 / 3.0;
  double fw = w, fh = w / aspect;
  if (fh > h) fh = h, fw = h * aspect;
  const double x0 = r.x + 0.5 * (w - fw), y0 = r.y + 0.5 * (h - fh);
  return {float(x0), float(y0), float(x0 + fw), float(y0 + fh)};
}

ViewInput2D ViewPanel::draw(ImVec2 size, const core::Scene& scene) {
  ViewInput2D input;
  const int w = std::max(int(size.x), 16), h = std::max(int(size.y), 16);
  origin_ = ImGui::GetCursorScreenPos();
  layout_ = render::composite_layout(w, h);
  if (om_large_) std::swap(layout_.view3d, layout_.om);

  // Render into the texture only when the picture changes.
  if (changes_ != drawn_changes_ || w != drawn_width_ || h != drawn_height_ || scene != drawn_scene_) {
    const auto t0 = std::chrono::steady_clock::now();
    GLint previous = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
    target_.bind(w, h);
    if (om_large_) {
      renderer_->begin_frame(w, h);
      renderer_->draw_3d(layout_.view3d, view3d_, scene);
      renderer_->draw_2d(layout_.view2d, view2d_, scene);
      renderer_->draw_om(layout_.om);
    } else {
      render::draw_composite(*renderer_, w, h, view3d_, view2d_, scene);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
    drawn_changes_ = changes_, drawn_width_ = w, drawn_height_ = h, drawn_scene_ = scene;
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++renders_;
  }
  // The input area, then the picture (GL textures start at the bottom row: flip v).
  ImGui::InvisibleButton("##views", {float(w), float(h)}, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  ImGui::GetWindowDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(target_.texture())),
                                       origin_, {origin_.x + float(w), origin_.y + float(h)}, {0, 1}, {1, 0});
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 mouse = io.MousePos;
  const auto inside = [&](const ImVec4& r) { return mouse.x >= r.x && mouse.x < r.z && mouse.y >= r.y && mouse.y < r.w; };

  // Where the tip is drawn (for overlays and the window tests).
  tip_pixel_3d_.reset();
  tip_pixel_2d_.reset();
  if (scene.tip && renderer_->has_height_map()) {
    const render::SceneScale sc = renderer_->scene_scale(view3d_, scene);
    const render::CameraFrame frame = renderer_->camera(layout_.view3d, view3d_, scene);
    const double R = render::enlarged_tip_radius(view3d_, sc, *scene.tip);
    const Eigen::Vector3d centre = sc.to_graphics(scene.tip->apex_m) + Eigen::Vector3d(0, 0, R);
    Eigen::Vector3d px;
    if (render::project_to_pixel(frame, centre, layout_.view3d.width, layout_.view3d.height, px))
      tip_pixel_3d_ = ImVec2{origin_.x + float(layout_.view3d.x + px.x()), origin_.y + float(layout_.view3d.y + px.y())};
    const render::PixelRect image = renderer_->image_rect_2d(layout_.view2d, view2d_);
    const core::HeightMap& m = renderer_->map_info();
    if (m.xreal_m > 0 && m.yreal_m > 0) {
      const double u = (scene.tip->apex_m.x() - m.xoff_m) / m.xreal_m, v = (scene.tip->apex_m.y() - m.yoff_m) / m.yreal_m;
      if (std::isfinite(u) && std::isfinite(v))  // a non-finite tip has no pixel
        tip_pixel_2d_ = ImVec2{origin_.x + float(image.x0 + u * image.width()), origin_.y + float(image.y0 + v * image.height())};
    }
  }

  // 3-D: orbit, pan, zoom, reset; a left click without drag picks the
  // surface point under the press (render/pick.hpp).
  const ImVec4 r3 = rect_3d(), r2 = rect_2d();
  const auto pick_3d = [&](ImVec2 p) -> std::optional<render::SurfacePick> {
    if (!renderer_->has_height_map()) return std::nullopt;
    const render::SceneScale sc = renderer_->scene_scale(view3d_, scene);
    const render::CameraFrame frame = renderer_->camera(layout_.view3d, view3d_, scene);
    return render::pick_3d(pick_surface_, sc, frame, layout_.view3d.width, layout_.view3d.height,
                           Eigen::Vector2d(p.x - r3.x, p.y - r3.y));
  };
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && inside(r3)) {
    dragging_3d_ = true;
    press_pick_3d_ = pick_3d(mouse);
    press_camera_ = view3d_.camera;
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && inside(r3)) dragging_3d_ = true;
  const bool moved = io.MouseDelta.x != 0 || io.MouseDelta.y != 0;
  if (dragging_3d_) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (moved) edit_3d().camera.rotate(-0.4 * io.MouseDelta.x, 0.3 * io.MouseDelta.y);
    } else if (ImGui::IsMouseDown(ImGuiMouseButton_Right)) {
      const render::CameraFrame frame = renderer_->camera(layout_.view3d, view3d_, scene);
      if (moved) edit_3d().camera.pan_pixels(io.MouseDelta.x, io.MouseDelta.y, frame);
    } else {
      dragging_3d_ = false;
      // Released within 4 px of the press: a click, not an orbit.
      const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.f);
      if (press_pick_3d_ && std::abs(d.x) + std::abs(d.y) < 4) {
        edit_3d().camera = press_camera_;
        input.clicked_3d = press_pick_3d_;
      }
      press_pick_3d_.reset();
    }
  }
  if (hovered && inside(r3) && io.MouseWheel != 0) edit_3d().camera.zoom_by(std::pow(1.15, double(io.MouseWheel)));
  if (hovered && inside(r3) && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    edit_3d().camera.reset();
    press_pick_3d_.reset();  // a double-click resets the view and moves nothing
  }
  // The surface point under the mouse, with its readout at the cursor.
  if (hovered && inside(r3) && !ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ImGui::IsMouseDown(ImGuiMouseButton_Right)) {
    input.hover_3d = pick_3d(mouse);
    if (input.hover_3d) {
      const core::HeightMap& m = renderer_->map_info();
      const Eigen::Vector3d& p = input.hover_3d->position_m;
      const std::string text = core::format_si(p.x() - m.xoff_m, "m") + ", " + core::format_si(p.y() - m.yoff_m, "m") +
                               ", " + core::format_si(p.z(), m.z_unit);
      ImDrawList* dl = ImGui::GetWindowDrawList();
      const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
      const ImVec2 at{std::min(mouse.x + 14, r3.z - ts.x - 8), std::max(mouse.y - ts.y - 10, r3.y + 4)};
      dl->AddRectFilled({at.x - 4, at.y - 2}, {at.x + ts.x + 4, at.y + ts.y + 2}, IM_COL32(0, 0, 0, 160), 3);
      dl->AddText(at, IM_COL32(235, 240, 245, 255), text.c_str());
    }
  }

  // 2-D: clicks and drags in sample metres.
  const auto pick = [&](ImVec2 p) {
    return renderer_->pick_2d(layout_.view2d, view2d_, Eigen::Vector2d(p.x - origin_.x, p.y - origin_.y));
  };
  if (hovered && inside(r2)) input.hover_m = pick(mouse);
  if (hovered && inside(r2) && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    if (input.hover_m) {
      dragging_2d_ = true;
      input.drag_started = true;
      input.drag_m = input.hover_m;
    }
  } else if (dragging_2d_) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (auto p = pick(mouse)) input.drag_m = p;
    } else {
      dragging_2d_ = false;
      input.drag_ended = true;
      const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.f);
      if (std::abs(d.x) + std::abs(d.y) < 4 && input.hover_m) input.clicked_m = input.hover_m;
      if (auto p = pick(mouse)) input.drag_m = p;
    }
  }
  // OM: clicks and drags in frame pixels (on the frame's image only).
  const ImVec4 ri = om_image_rect();
  const auto om_pixel = [&](ImVec2 p) -> std::optional<Eigen::Vector2d> {
    if (om_width_ <= 0 || ri.z <= ri.x || p.x < ri.x || p.x >= ri.z || p.y < ri.y || p.y >= ri.w) return std::nullopt;
    return Eigen::Vector2d((p.x - ri.x) * om_width_ / (ri.z - ri.x), (p.y - ri.y) * om_height_ / (ri.w - ri.y));
  };
  if (hovered) input.om_hover_px = om_pixel(mouse);
  if (hovered && input.om_hover_px && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) input.om_right_click_px = input.om_hover_px;
  if (hovered && input.om_hover_px && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    dragging_om_ = true;
    om_drag_from_ = input.om_hover_px;
  } else if (dragging_om_) {
    const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.f);
    const bool moved = std::abs(d.x) + std::abs(d.y) >= 4;
    if (auto p = om_pixel(mouse); p && moved) input.om_drag_from_px = om_drag_from_, input.om_drag_px = p;
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      dragging_om_ = false;
      if (!moved) input.om_click_px = om_drag_from_;
      else input.om_drag_ended = true;
    }
  }
  return input;
}

}  // namespace telenano::app::gui
