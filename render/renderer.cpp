#include "render/renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "physics/core/error.hpp"
#include "physics/core/si_format.hpp"
#include "render/font.hpp"
#include "render/mipmap.hpp"
#include "render/overlay.hpp"
#include "render/shader.hpp"

namespace telenano::render {

double enlarged_tip_radius(const View3DSettings& s, const SceneScale& scale, const core::TipState& tip) {
  return std::max(reference_units(s.enlarged_tip_radius, s.xy_range), tip.radius_m * scale.alpha_xy);
}

namespace {

// The headlight: from the eye, a little up and to the left (view space).
const Eigen::Vector3f kLightView = Eigen::Vector3f(-0.35f, 0.45f, 1.0f).normalized();

const Rgba kWhite(1.f, 1.f, 1.f, 1.f);
const Rgba kLabel(0.92f, 0.94f, 0.97f, 1.f);
const Rgba kTipColor2d(1.f, 0.25f, 0.2f, 1.f);
const Rgba kTraceColor(1.f, 0.85f, 0.1f, 0.95f);
const Rgba kParticleColor2d(1.f, 0.62f, 0.1f, 1.f);
const Rgba kSelectedColor2d(0.3f, 1.f, 0.5f, 1.f);

Eigen::Matrix4f translate_scale(const Eigen::Vector3d& t, const Eigen::Vector3d& s) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = float(s.x());
  m(1, 1) = float(s.y());
  m(2, 2) = float(s.z());
  m.block<3, 1>(0, 3) = t.cast<float>();
  return m;
}

}  // namespace

Renderer::Renderer(const RendererConfig& config) : shaders_dir_(config.shaders_dir) {
  terrain_program_ = Program::from_files(shaders_dir_, "terrain");
  mesh_program_ = Program::from_files(shaders_dir_, "mesh");
  color3d_program_ = Program::from_files(shaders_dir_, "color3d");
  background_program_ = Program::from_files(shaders_dir_, "background");
  image_program_ = Program::from_files(shaders_dir_, "image2d");
  const std::string font_path = config.font_path.empty() ? default_font_path() : config.font_path;
  try {
    font_ = std::make_unique<Font>(font_path);
  } catch (const std::exception& e) {
    font_error_ = e.what();
  }
  overlay_ = std::make_unique<Overlay>(shaders_dir_, font_.get());
  terrain_ = std::make_unique<Terrain>();
  sphere_ = std::make_unique<GpuMesh>(make_sphere());
  glGenTextures(1, &colormap_texture_);
  glGenTextures(1, &om_texture_);
  glGenVertexArrays(1, &empty_vao_);
  glGenVertexArrays(1, &ribbon_vao_);
  glGenBuffers(1, &ribbon_vbo_);
  glBindVertexArray(ribbon_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  // Samplers: the surface reads bilinearly, averaging (mipmaps) where
  // samples are smaller than pixels; the 2-D image shows samples as squares
  // when magnified and averages them when minified.
  glGenSamplers(1, &surface_sampler_);
  glSamplerParameteri(surface_sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glSamplerParameteri(surface_sampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenSamplers(1, &image_sampler_);
  glSamplerParameteri(image_sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glSamplerParameteri(image_sampler_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  for (GLuint s : {surface_sampler_, image_sampler_}) {
    glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  check_gl("Renderer");
}

Renderer::~Renderer() {
  const GLuint textures[] = {colormap_texture_, om_texture_};
  glDeleteTextures(2, textures);
  glDeleteVertexArrays(1, &empty_vao_);
  glDeleteVertexArrays(1, &ribbon_vao_);
  glDeleteBuffers(1, &ribbon_vbo_);
  glDeleteSamplers(1, &surface_sampler_);
  glDeleteSamplers(1, &image_sampler_);
}

// ---------------------------------------------------------------- inputs

void Renderer::set_height_map(const core::HeightMap& map) {
  map.validate();
  if (map.xres < 2 || map.yres < 2)
    throw InputError("the views need a map of at least 2x2 samples, not " + std::to_string(map.xres) + "x" +
                     std::to_string(map.yres));
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (map.xres > max_size || map.yres > max_size)
    throw InputError("the map's " + std::to_string(map.xres) + "x" + std::to_string(map.yres) +
                     " samples exceed this GL's texture limit of " + std::to_string(max_size) + " (resample it)");
  range_ = height_range(map);
  const std::vector<float> heights = normalized_heights(map, range_);
  terrain_->upload(heights, map.xres, map.yres);
  // Height bounds of kContentBlocks² blocks, for framing the camera.
  content_zmin_.assign(kContentBlocks * kContentBlocks, 1.f);
  content_zmax_.assign(kContentBlocks * kContentBlocks, 0.f);
  for (int r = 0; r < map.yres; ++r)
    for (int c = 0; c < map.xres; ++c) {
      const std::size_t b = std::size_t(std::min(r * kContentBlocks / map.yres, kContentBlocks - 1) * kContentBlocks +
                                        std::min(c * kContentBlocks / map.xres, kContentBlocks - 1));
      const float z = heights[std::size_t(r) * std::size_t(map.xres) + std::size_t(c)];
      content_zmin_[b] = std::min(content_zmin_[b], z);
      content_zmax_[b] = std::max(content_zmax_[b], z);
    }
  check_gl("Renderer::set_height_map");
  map_info_ = map;
  map_info_.data.clear();
  map_info_.data.shrink_to_fit();
  has_map_ = true;
}

void Renderer::set_om_frame(const core::Image& frame, core::PixelOrder order) {
  if (frame.channels != 3 || frame.width < 1 || frame.height < 1 ||
      frame.pixels.size() != std::size_t(frame.width) * std::size_t(frame.height) * 3)
    throw std::runtime_error("OM frame: expected 8-bit 3-channel pixels");
  glBindTexture(GL_TEXTURE_2D, om_texture_);
  upload_mipmapped(GL_RGB8, order == core::PixelOrder::bgr ? GL_BGR : GL_RGB, frame.pixels, frame.width, frame.height, 3);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl("Renderer::set_om_frame");
  om_width_ = frame.width;
  om_height_ = frame.height;
}

void Renderer::set_tip_meshes(const core::MeshData& tip, const core::MeshData& cantilever) {
  tip_mesh_ = std::make_unique<GpuMesh>(tip);
  cantilever_mesh_ = std::make_unique<GpuMesh>(cantilever);
}

void Renderer::upload_colormap(Colormap map) {
  if (uploaded_colormap_ == map) return;
  const auto& table = colormap_table(map);
  glBindTexture(GL_TEXTURE_2D, colormap_texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, table.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  uploaded_colormap_ = map;
}

// ---------------------------------------------------------------- geometry

SceneScale Renderer::scene_scale(const View3DSettings& s, const core::Scene& scene) const {
  if (!has_map_) return SceneScale{};
  std::optional<std::pair<double, double>> objects;
  if (s.show_particles)
    for (const auto& p : scene.particles) {
      const double lo = p.center_m.z() - p.radius_m, hi = p.center_m.z() + p.radius_m;
      objects = objects ? std::pair{std::min(objects->first, lo), std::max(objects->second, hi)} : std::pair{lo, hi};
    }
  return make_scene_scale(map_info_, range_, s.xy_range, s.z_range, objects);
}

CameraFrame Renderer::camera(const Viewport& vp, const View3DSettings& s, const core::Scene& scene) const {
  const SceneScale sc = scene_scale(s, scene);
  // The content: each block of the map at its lowest and highest sample,
  // the block's four corners (and the walls' base).
  std::vector<Eigen::Vector3d> content;
  const int n = kContentBlocks;
  // Particles drawn over the map reach up to the top of the range.
  const double objects_top = s.show_particles && !scene.particles.empty() ? s.z_range : 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double zlo = s.walls ? reference_units(kWallsBase, s.xy_range)
                                 : sc.surface_offset + content_zmin_[std::size_t(j * n + i)] * sc.surface_scale;
      const double zhi = std::max(sc.surface_offset + content_zmax_[std::size_t(j * n + i)] * sc.surface_scale,
                                  objects_top);
      for (int c = 0; c < 4; ++c) {
        const double x = -sc.half_width + 2 * sc.half_width * (i + (c & 1)) / n;
        const double y = sc.half_depth - 2 * sc.half_depth * (j + (c >> 1)) / n;
        content.emplace_back(x, y, zlo);
        content.emplace_back(x, y, zhi);
      }
    }
  // Room for the axes' tick labels and the scale bar beside the edges.
  if (s.axes || s.scale_bar) {
    const double out = reference_units(s.axes ? 0.45 : 0.25, s.xy_range);
    for (const double x : {-sc.half_width - out, sc.half_width + out})
      for (const double y : {-sc.half_depth - out, sc.half_depth + out}) content.emplace_back(x, y, 0.0);
    if (s.axes)
      for (const double x : {-sc.half_width, sc.half_width})
        for (const double y : {-sc.half_depth, sc.half_depth}) content.emplace_back(x, y, s.z_range + out * 0.5);
  }
  return camera_frame(s.camera, Eigen::Vector3d(0, 0, 0.5 * s.z_range), content, vp.width, vp.height);
}

double Renderer::map_aspect() const {
  return has_map_ && map_info_.yreal_m > 0 ? map_info_.xreal_m / map_info_.yreal_m : 1.0;
}

double Renderer::om_aspect() const { return om_width_ > 0 ? double(om_width_) / double(om_height_) : 4.0 / 3.0; }

namespace {
// The colour bar's share of a 2-D view (bar, gap and labels).
int color_bar_width(const View2DSettings& s, const Viewport& vp) {
  return s.color_bar && vp.width >= 240 ? 92 : 0;
}

PixelRect fit_rect(double x, double y, double w, double h, double aspect) {
  double fw = w, fh = w / aspect;
  if (fh > h) {
    fh = h;
    fw = h * aspect;
  }
  const double x0 = x + 0.5 * (w - fw), y0 = y + 0.5 * (h - fh);
  return {float(x0), float(y0), float(x0 + fw), float(y0 + fh)};
}
}  // namespace

PixelRect Renderer::image_rect_2d(const Viewport& vp, const View2DSettings& s) const {
  const int m = std::max(s.margin_px, 0);
  const int bar = color_bar_width(s, vp);
  return fit_rect(vp.x + m, vp.y + m, std::max(vp.width - 2 * m - bar, 1), std::max(vp.height - 2 * m, 1), map_aspect());
}

std::optional<Eigen::Vector2d> Renderer::pick_2d(const Viewport& vp, const View2DSettings& s,
                                                 const Eigen::Vector2d& px) const {
  if (!has_map_) return std::nullopt;
  const PixelRect r = image_rect_2d(vp, s);
  const double u = (px.x() - r.x0) / r.width(), v = (px.y() - r.y0) / r.height();
  if (u < 0 || u > 1 || v < 0 || v > 1) return std::nullopt;
  return Eigen::Vector2d(map_info_.xoff_m + u * map_info_.xreal_m, map_info_.yoff_m + v * map_info_.yreal_m);
}

// ---------------------------------------------------------------- frame

void Renderer::begin_frame(int w, int h) {
  target_width_ = std::max(w, 1);
  target_height_ = std::max(h, 1);
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, target_width_, target_height_);
  glClearColor(0.055f, 0.06f, 0.07f, 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::set_panel(const Viewport& vp) {
  const int gl_y = target_height_ - vp.y - vp.height;
  glViewport(vp.x, gl_y, vp.width, vp.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, gl_y, vp.width, vp.height);
}

void Renderer::draw_background(const View3DSettings& s) {
  if (!s.gradient_background) {
    glClearColor(s.background_bottom.x(), s.background_bottom.y(), s.background_bottom.z(), 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    return;
  }
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  background_program_->use();
  background_program_->set("u_top", s.background_top);
  background_program_->set("u_bottom", s.background_bottom);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

// ---------------------------------------------------------------- 3-D view

TerrainDrawStats Renderer::draw_3d(const Viewport& vp, const View3DSettings& s, const core::Scene& scene) {
  set_panel(vp);
  draw_background(s);
  TerrainDrawStats stats;
  if (!has_map_) {
    overlay_->begin(target_width_, target_height_);
    overlay_->text(float(vp.x + vp.width / 2), float(vp.y + vp.height / 2), "no height map", 16, kLabel, Align::center);
    glViewport(0, 0, target_width_, target_height_);
    overlay_->flush();
    glDisable(GL_SCISSOR_TEST);
    return stats;
  }
  const SceneScale scale = scene_scale(s, scene);
  const CameraFrame frame = camera(vp, s, scene);
  const Eigen::Matrix4f vp_matrix = frame.projection * frame.view;
  upload_colormap(s.colormap);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  Program& p = *terrain_program_;
  p.use();
  p.set("u_view_projection", vp_matrix);
  p.set("u_view", frame.view);
  p.set("u_heights", 0);
  p.set("u_colormap", 1);
  glUniform2i(p.location("u_size"), terrain_->xres(), terrain_->yres());
  p.set("u_cell", Eigen::Vector2f(float(scale.alpha_xy * map_info_.dx_m()), float(scale.alpha_xy * map_info_.dy_m())));
  p.set("u_alpha_z_dz", float(scale.surface_scale));
  p.set("u_z_offset", float(scale.surface_offset));
  p.set("u_base_z", float(reference_units(kWallsBase, s.xy_range)));
  p.set("u_light_view", kLightView);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, terrain_->height_texture());
  glBindSampler(0, surface_sampler_);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, colormap_texture_);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, terrain_->gradient_texture());
  glBindSampler(2, surface_sampler_);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_2D, terrain_->max_texture());
  glActiveTexture(GL_TEXTURE0);
  p.set("u_gradients", 2);
  p.set("u_max_heights", 3);
  p.set("u_eye", Eigen::Vector3f(frame.eye.cast<float>()));
  p.set("u_march_nodes", s.march_nodes);
  p.set("u_max_top_level", terrain_->max_levels() - 1);

  Terrain::Frame tf;
  tf.view_projection = vp_matrix;
  tf.eye = frame.eye;
  tf.half_extent = {scale.half_width, scale.half_depth};
  tf.z_scale = scale.surface_scale;
  tf.z_offset = scale.surface_offset;
  tf.focal_px = frame.focal_px;
  tf.ortho_px_per_unit = frame.ortho_px_per_unit;
  tf.max_error_px = s.max_error_px;
  tf.naive = !s.lod;
  stats = terrain_->draw(p, tf);
  if (s.walls) terrain_->draw_walls(p);
  glBindSampler(0, 0);
  glBindSampler(2, 0);

  draw_objects(frame, scale, s, scene);
  draw_trail(frame, scale, scene, s.trail_width_px, vp);
  draw_3d_labels(vp, frame, scale, s);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  check_gl("Renderer::draw_3d");
  return stats;
}

void Renderer::draw_objects(const CameraFrame& frame, const SceneScale& scale, const View3DSettings& s,
                            const core::Scene& scene) {
  Program& m = *mesh_program_;
  m.use();
  m.set("u_view", frame.view);
  m.set("u_projection", frame.projection);
  m.set("u_light_view", kLightView);
  const auto draw = [&](const GpuMesh& mesh, const Eigen::Matrix4f& model, const Rgba& color, float shininess,
                        float specular) {
    m.set("u_model", model);
    const Eigen::Matrix3f normal = (frame.view * model).topLeftCorner<3, 3>().inverse().transpose();
    m.set("u_normal_matrix", normal);
    m.set("u_color", color);
    m.set("u_shininess", shininess);
    m.set("u_specular", specular);
    mesh.draw();
  };
  // Particles: spheres under the surface's scaling (Eq. 4.2-4.3).
  for (const auto& particle : s.show_particles ? scene.particles : std::vector<core::ParticleState>{}) {
    const Eigen::Vector3d c = scale.to_graphics(particle.center_m);
    const double r = particle.radius_m;
    const Rgba color = particle.selected  ? Rgba(0.55f, 1.0f, 0.6f, 1.f)
                       : particle.neutral ? Rgba(0.66f, 0.68f, 0.72f, 1.f)
                                          : Rgba(1.0f, 0.78f, 0.32f, 1.f);
    draw(*sphere_, translate_scale(c, {r * scale.alpha_xy, r * scale.alpha_xy, r * scale.alpha_z}), color, 60.f, 0.5f);
  }
  if (!scene.tip) return;
  const core::TipState& tip = *scene.tip;
  const Eigen::Vector3d apex = scale.to_graphics(tip.apex_m);
  if (s.tip_model == TipModel::mesh && tip_mesh_) {
    // The meshes keep their true shape: one scale, α_xy, on all three axes.
    const Eigen::Matrix4f model = translate_scale(apex, Eigen::Vector3d::Constant(scale.alpha_xy));
    draw(*tip_mesh_, model, Rgba(0.66f, 0.70f, 0.78f, 1.f), 32.f, 0.35f);
    // The beam is see-through, or it would hide most of the map behind it.
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    draw(*cantilever_mesh_, model, Rgba(0.80f, 0.76f, 0.68f, 0.35f), 24.f, 0.3f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    return;
  }
  const Rgba color = tip.in_contact ? Rgba(1.0f, 0.42f, 0.35f, 1.f) : Rgba(0.62f, 0.78f, 1.0f, 1.f);
  if (s.tip_scale == TipScale::true_scale) {
    const double r = tip.radius_m;
    const Eigen::Vector3d c = scale.to_graphics(tip.apex_m + Eigen::Vector3d(0, 0, r));
    draw(*sphere_, translate_scale(c, {r * scale.alpha_xy, r * scale.alpha_xy, r * scale.alpha_z}), color, 40.f, 0.5f);
  } else {
    const double R = enlarged_tip_radius(s, scale, tip);
    draw(*sphere_, translate_scale(apex + Eigen::Vector3d(0, 0, R), Eigen::Vector3d::Constant(R)), color, 40.f, 0.5f);
  }
}

// The trail as a ribbon facing the eye, fading with age, pulled a few
// pixels towards the eye so that it is not buried in the surface it traces.
void Renderer::draw_trail(const CameraFrame& frame, const SceneScale& scale, const core::Scene& scene,
                          float width_px, const Viewport&) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<float> alpha;
  for (const auto& t : scene.trail) {
    if (scene.trail_duration_s > 0 && t.age_s > scene.trail_duration_s) continue;
    const double a = scene.trail_duration_s > 0 ? 1.0 - t.age_s / scene.trail_duration_s : 1.0;
    Eigen::Vector3d g = scale.to_graphics(t.position_m);
    const double d = (frame.eye - g).norm();
    g += (frame.eye - g).normalized() * (4.0 / std::max(frame.pixels(1.0, d), 1e-9));  // 4 px towards the eye
    pts.push_back(g);
    alpha.push_back(float(std::clamp(a, 0.0, 1.0)));
  }
  if (pts.size() < 2) return;
  std::vector<float> v;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector3d seg = pts[i + 1] - pts[i];
    if (seg.norm() < 1e-12) continue;
    const auto side_at = [&](const Eigen::Vector3d& p) {
      const double half = 0.5 * width_px / std::max(frame.pixels(1.0, (frame.eye - p).norm()), 1e-9);
      return Eigen::Vector3d(seg.cross(frame.eye - p).normalized() * half);
    };
    const Eigen::Vector3d s0 = side_at(pts[i]), s1 = side_at(pts[i + 1]);
    const Eigen::Vector3d q[6] = {pts[i] + s0, pts[i] - s0, pts[i + 1] - s1, pts[i] + s0, pts[i + 1] - s1, pts[i + 1] + s1};
    const float a[6] = {alpha[i], alpha[i], alpha[i + 1], alpha[i], alpha[i + 1], alpha[i + 1]};
    for (int k = 0; k < 6; ++k)
      v.insert(v.end(), {float(q[k].x()), float(q[k].y()), float(q[k].z()), 0.25f, 0.95f, 1.0f, a[k]});
  }
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  color3d_program_->use();
  color3d_program_->set("u_view_projection", Eigen::Matrix4f(frame.projection * frame.view));
  glBindVertexArray(ribbon_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(v.size() / 7));
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void Renderer::draw_3d_labels(const Viewport& vp, const CameraFrame& frame, const SceneScale& sc,
                              const View3DSettings& s) {
  if (!s.scale_bar && !s.axes) return;
  overlay_->begin(target_width_, target_height_);
  const auto to_px = [&](const Eigen::Vector3d& g, Eigen::Vector2f& out) {
    Eigen::Vector3d p;
    if (!project_to_pixel(frame, g, vp.width, vp.height, p)) return false;
    out = Eigen::Vector2f(float(p.x() + vp.x), float(p.y() + vp.y));
    return true;
  };
  const double hw = sc.half_width, hd = sc.half_depth;
  const double unit = reference_units(1.0, s.xy_range);  // label offsets scale with the drawing
  const double az = s.camera.azimuth_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector2d toward_eye(std::sin(az), -std::cos(az));
  const float text_px = std::clamp(float(vp.height) / 40.f, 11.f, 20.f);

  // The edges: start, direction along the edge, outward normal, physical length.
  struct Edge {
    Eigen::Vector3d start, dir;
    Eigen::Vector3d outward;
    double length_m;
  };
  const double width_m = sc.alpha_xy > 0 ? 2 * hw / sc.alpha_xy : 0, depth_m = sc.alpha_xy > 0 ? 2 * hd / sc.alpha_xy : 0;
  const Edge edges[4] = {{{-hw, -hd, 0}, {1, 0, 0}, {0, -1, 0}, width_m},
                         {{hw, hd, 0}, {-1, 0, 0}, {0, 1, 0}, width_m},
                         {{-hw, hd, 0}, {0, -1, 0}, {-1, 0, 0}, depth_m},
                         {{hw, -hd, 0}, {0, 1, 0}, {1, 0, 0}, depth_m}};
  const auto facing = [&](const Edge& e) { return e.outward.head<2>().dot(toward_eye); };

  if (s.axes) {
    // x and y axes along the two edges facing the eye, z at the front corner.
    const Edge& ex = facing(edges[0]) >= facing(edges[1]) ? edges[0] : edges[1];
    const Edge& ey = facing(edges[2]) >= facing(edges[3]) ? edges[2] : edges[3];
    const Rgba axis_color(0.85f, 0.88f, 0.92f, 0.9f);
    const auto axis = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& out, double from,
                          double span, const std::string& u, const char* name, bool skip_first) {
      Eigen::Vector2f pa, pb;
      if (!to_px(a, pa) || !to_px(b, pb)) return;
      overlay_->line(pa, pb, 1.5f, axis_color);
      const double step = core::nice_step(span, 4);
      for (double t = skip_first ? step : 0; t <= span * (1 + 1e-9) && step > 0; t += step) {
        const Eigen::Vector3d p = a + (b - a) * (t / span);
        Eigen::Vector2f q0, q1, ql;
        if (!to_px(p, q0) || !to_px(p + out * 0.05 * unit, q1) || !to_px(p + out * 0.16 * unit, ql)) continue;
        overlay_->line(q0, q1, 1.5f, axis_color);
        overlay_->outlined_text(ql.x(), ql.y() + 0.35f * text_px, core::format_si_like(from + t, from + span, u),
                                text_px * 0.85f, kLabel, Align::center);
      }
      Eigen::Vector2f pn;
      if (to_px(b + (b - a).normalized() * 0.12 * unit + out * 0.1 * unit, pn))
        overlay_->outlined_text(pn.x(), pn.y(), name, text_px, kLabel, Align::center);
    };
    const Eigen::Vector3d x0(-hw, ex.start.y(), 0), x1(hw, ex.start.y(), 0);
    axis(x0, x1, ex.outward, 0, width_m, "m", "x", false);
    // Sample y grows down the image rows, i.e. towards graphics -y: y = 0 is the back edge.
    const Eigen::Vector3d y0(ey.start.x(), hd, 0), y1(ey.start.x(), -hd, 0);
    axis(y0, y1, ey.outward, 0, depth_m, "m", "y", false);
    // z rises at the far end of the x axis from the y axis.
    const Eigen::Vector3d corner(-ey.start.x(), ex.start.y(), 0);
    const std::string zu = map_info_.z_unit.empty() ? "" : map_info_.z_unit;
    if (!sc.flat)
      axis(corner, corner + Eigen::Vector3d(0, 0, s.z_range), (ex.outward + Eigen::Vector3d(corner.x() > 0 ? 1 : -1, 0, 0)).normalized(),
           0, sc.z_max - sc.z_min, zu, "z", true);  // its 0 sits at the x axis' end
  }
  if (s.scale_bar && sc.alpha_xy > 0) {
    const Edge* best = &edges[0];
    for (const Edge& e : edges)
      if (facing(e) > facing(*best) + 1e-9) best = &e;
    const core::ScaleBar bar = core::choose_scale_bar(0.4 * best->length_m);
    const double offset = (s.axes ? 0.42 : 0.12) * unit;
    const double along = 0.5 * (best->length_m - bar.length_m) * sc.alpha_xy;  // centred on the edge
    const Eigen::Vector3d a = best->start + best->dir * along + best->outward * offset;
    const Eigen::Vector3d b = a + best->dir * (bar.length_m * sc.alpha_xy);
    Eigen::Vector2f pa, pb, pl;
    if (to_px(a, pa) && to_px(b, pb) && to_px(0.5 * (a + b) + best->outward * 0.1 * unit, pl)) {
      const Rgba shadow(0.f, 0.f, 0.f, 0.5f);
      overlay_->line(pa, pb, 5.f, shadow);
      overlay_->line(pa, pb, 3.f, kWhite);
      overlay_->outlined_text(pl.x(), pl.y() + 0.35f * text_px, bar.label, text_px, kWhite, Align::center);
    }
  }
  glViewport(0, 0, target_width_, target_height_);
  overlay_->flush();
  glEnable(GL_DEPTH_TEST);
}

// ---------------------------------------------------------------- 2-D view

void Renderer::draw_2d(const Viewport& vp, const View2DSettings& s, const core::Scene& scene) {
  set_panel(vp);
  glClearColor(0.055f, 0.06f, 0.07f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  overlay_->begin(target_width_, target_height_);
  if (!has_map_) {
    overlay_->text(float(vp.x + vp.width / 2), float(vp.y + vp.height / 2), "no height map", 16, kLabel, Align::center);
    glViewport(0, 0, target_width_, target_height_);
    overlay_->flush();
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  upload_colormap(s.colormap);
  const PixelRect r = image_rect_2d(vp, s);
  glViewport(0, 0, target_width_, target_height_);
  image_program_->use();
  image_program_->set("u_target", Eigen::Vector2f(float(target_width_), float(target_height_)));
  image_program_->set("u_rect", Eigen::Vector4f(r.x0, r.y0, r.x1, r.y1));
  image_program_->set("u_mode", 0);
  image_program_->set("u_flat", range_.flat ? 1 : 0);  // no height range: the colour map's middle
  image_program_->set("u_image", 0);
  image_program_->set("u_colormap", 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, terrain_->height_texture());
  glBindSampler(0, image_sampler_);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, colormap_texture_);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glBindVertexArray(0);
  glBindSampler(0, 0);

  // Overlays, in sample coordinates mapped onto the image rectangle.
  const core::HeightMap& m = map_info_;
  const auto to_px = [&](double x_m, double y_m) {
    return Eigen::Vector2f(float(r.x0 + (x_m - m.xoff_m) / m.xreal_m * r.width()),
                           float(r.y0 + (y_m - m.yoff_m) / m.yreal_m * r.height()));
  };
  const float px_per_m = float(r.width() / m.xreal_m);
  const Rgba outline(0.f, 0.f, 0.f, 0.6f);
  for (const auto& trace : s.traces_m) {
    std::vector<Eigen::Vector2f> pts;
    for (const auto& p : trace) pts.push_back(to_px(p.x(), p.y()));
    overlay_->polyline(pts, 3.5f, outline);
    overlay_->polyline(pts, 2.f, kTraceColor);
  }
  if (s.profile_m) {
    const Eigen::Vector2f a = to_px((*s.profile_m)[0].x(), (*s.profile_m)[0].y());
    const Eigen::Vector2f b = to_px((*s.profile_m)[1].x(), (*s.profile_m)[1].y());
    overlay_->line(a, b, 4.f, outline);
    overlay_->line(a, b, 2.f, Rgba(0.35f, 0.85f, 1.f, 1.f));
    for (const auto& [p, name] : {std::pair{a, "A"}, std::pair{b, "B"}}) {
      overlay_->disc(p, 4.5f, outline);
      overlay_->disc(p, 3.f, Rgba(0.35f, 0.85f, 1.f, 1.f));
      overlay_->outlined_text(p.x() + 6, p.y() - 6, name, 13.f, kWhite);
    }
    const double length_m = ((*s.profile_m)[1] - (*s.profile_m)[0]).norm();
    const Eigen::Vector2f mid = 0.5f * (a + b);
    overlay_->outlined_text(mid.x() + 6, mid.y() + 16, core::format_si(length_m, "m"), 12.f, kWhite);
  }
  if (s.show_particles)
    for (const auto& p : scene.particles) {
      const Eigen::Vector2f c = to_px(p.center_m.x(), p.center_m.y());
      const float rad = std::max(float(p.radius_m) * px_per_m, 3.f);
      const Rgba col = p.selected ? kSelectedColor2d : p.neutral ? Rgba(0.82f, 0.84f, 0.88f, 1.f) : kParticleColor2d;
      overlay_->circle(c, rad, 3.f, outline);
      overlay_->circle(c, rad, 1.5f, col);
      if (p.selected) overlay_->disc(c, rad, Rgba(col.x(), col.y(), col.z(), 0.25f));
    }
  if (s.show_trail && scene.trail.size() >= 2) {
    for (std::size_t i = 1; i < scene.trail.size(); ++i) {
      const auto &p0 = scene.trail[i - 1], &p1 = scene.trail[i];
      if (scene.trail_duration_s > 0 && p1.age_s > scene.trail_duration_s) continue;
      const float a = scene.trail_duration_s > 0 ? float(std::clamp(1.0 - p1.age_s / scene.trail_duration_s, 0.0, 1.0)) : 1.f;
      overlay_->line(to_px(p0.position_m.x(), p0.position_m.y()), to_px(p1.position_m.x(), p1.position_m.y()), 2.f,
                     Rgba(0.25f, 0.95f, 1.f, a));
    }
  }
  if (s.show_tip && scene.tip) {
    const Eigen::Vector2f c = to_px(scene.tip->apex_m.x(), scene.tip->apex_m.y());
    const Rgba col = scene.tip->in_contact ? Rgba(1.f, 0.2f, 0.9f, 1.f) : kTipColor2d;
    for (const auto& d : {Eigen::Vector2f(1, 0), Eigen::Vector2f(0, 1)}) {
      overlay_->line(c - 11.f * d, c - 4.f * d, 3.5f, outline);
      overlay_->line(c + 4.f * d, c + 11.f * d, 3.5f, outline);
      overlay_->line(c - 11.f * d, c - 4.f * d, 2.f, col);
      overlay_->line(c + 4.f * d, c + 11.f * d, 2.f, col);
    }
    overlay_->circle(c, 4.f, 3.f, outline);
    overlay_->circle(c, 4.f, 1.5f, col);
  }
  if (s.scale_bar) draw_scale_bar_2d(r, std::clamp(r.height() / 28.f, 11.f, 18.f));
  if (color_bar_width(s, vp) > 0) draw_color_bar_2d(r, s, vp);
  overlay_->flush();
  glDisable(GL_SCISSOR_TEST);
  check_gl("Renderer::draw_2d");
}

void Renderer::draw_scale_bar_2d(const PixelRect& r, float text_px) {
  const core::ScaleBar bar = core::choose_scale_bar(0.3 * map_info_.xreal_m);
  if (bar.length_m <= 0) return;
  const float len = float(bar.length_m / map_info_.xreal_m) * r.width();
  const float pad = std::max(6.f, r.height() * 0.03f);
  const float x0 = r.x0 + pad + 6, y = r.y1 - pad - 6;
  const float label_w = overlay_->text_width(bar.label, text_px);
  const float box_w = std::max(len, label_w) + 12;
  overlay_->rect(x0 - 6, y - text_px - 12, x0 - 6 + box_w, y + 6, Rgba(0.f, 0.f, 0.f, 0.45f));
  overlay_->rect(x0, y - 3, x0 + len, y, kWhite);
  overlay_->text(x0 + 0.5f * len, y - 7, bar.label, text_px, kWhite, Align::center);
}

void Renderer::draw_color_bar_2d(const PixelRect& r, const View2DSettings& s, const Viewport&) {
  const float x0 = r.x1 + 10, x1 = x0 + 14;
  const auto& table = colormap_table(s.colormap);
  const int steps = std::max(int(r.height() / 2), 2);
  for (int i = 0; i < steps; ++i) {
    const float t0 = float(i) / float(steps), t1 = float(i + 1) / float(steps);
    const auto& c = table[std::size_t(std::lround((1.0 - (t0 + t1) / 2) * 255))];
    overlay_->rect(x0, r.y0 + t0 * r.height(), x1, r.y0 + t1 * r.height() + 0.5f,
                   Rgba(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f));
  }
  const float tp = std::clamp(r.height() / 30.f, 10.f, 14.f);
  const std::string u = map_info_.z_unit;
  const double ref = std::max(std::abs(range_.max), std::abs(range_.min));
  overlay_->text(x1 + 4, r.y0 + tp, core::format_si_like(range_.max, ref, u), tp, kLabel);
  overlay_->text(x1 + 4, r.y1, core::format_si_like(range_.min, ref, u), tp, kLabel);
}

// ---------------------------------------------------------------- OM panel

void Renderer::draw_om(const Viewport& vp) {
  set_panel(vp);
  glClearColor(0.f, 0.f, 0.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glViewport(0, 0, target_width_, target_height_);
  if (om_width_ == 0) {
    overlay_->begin(target_width_, target_height_);
    overlay_->text(float(vp.x + vp.width / 2), float(vp.y + vp.height / 2), "no microscope image", 16, kLabel,
                   Align::center);
    overlay_->flush();
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  const PixelRect r = fit_rect(vp.x, vp.y, vp.width, vp.height, om_aspect());
  image_program_->use();
  image_program_->set("u_target", Eigen::Vector2f(float(target_width_), float(target_height_)));
  image_program_->set("u_rect", Eigen::Vector4f(r.x0, r.y0, r.x1, r.y1));
  image_program_->set("u_mode", 1);
  image_program_->set("u_image", 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, om_texture_);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  check_gl("Renderer::draw_om");
}

}  // namespace telenano::render
