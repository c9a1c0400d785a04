#include "render/overlay.hpp"

#include <cmath>

namespace telenano::render {

Overlay::Overlay(const std::string& shaders_dir, const Font* font)
    : font_(font), program_(Program::from_files(shaders_dir, "overlay")) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  const auto stride = GLsizei(sizeof(Vertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, u)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, r)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, textured)));
  glBindVertexArray(0);
}

Overlay::~Overlay() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void Overlay::begin(int w, int h) {
  width_ = std::max(w, 1);
  height_ = std::max(h, 1);
  vertices_.clear();
}

void Overlay::push(float x, float y, float u, float v, const Rgba& c, float textured) {
  vertices_.push_back({x, y, u, v, c.x(), c.y(), c.z(), c.w(), textured});
}

void Overlay::triangle(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, const Rgba& color) {
  push(a.x(), a.y(), 0, 0, color, 0);
  push(b.x(), b.y(), 0, 0, color, 0);
  push(c.x(), c.y(), 0, 0, color, 0);
}

void Overlay::rect(float x0, float y0, float x1, float y1, const Rgba& color) {
  triangle({x0, y0}, {x1, y0}, {x1, y1}, color);
  triangle({x0, y0}, {x1, y1}, {x0, y1}, color);
}

void Overlay::line(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float width_px, const Rgba& color) {
  Eigen::Vector2f d = b - a;
  const float len = d.norm();
  if (len < 1e-6f) return;
  d /= len;
  const Eigen::Vector2f n = Eigen::Vector2f(-d.y(), d.x()) * (0.5f * width_px);
  triangle(a + n, b + n, b - n, color);
  triangle(a + n, b - n, a - n, color);
}

void Overlay::polyline(const std::vector<Eigen::Vector2f>& pts, float width_px, const Rgba& color) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    line(pts[i - 1], pts[i], width_px, color);
    if (i + 1 < pts.size()) disc(pts[i], 0.5f * width_px, color);  // round joints
  }
}

void Overlay::circle(const Eigen::Vector2f& c, float r, float width_px, const Rgba& color) {
  const int n = std::clamp(int(r * 0.8f) + 12, 12, 96);
  for (int i = 0; i < n; ++i) {
    const float a0 = 6.2831853f * float(i) / float(n), a1 = 6.2831853f * float(i + 1) / float(n);
    const Eigen::Vector2f d0(std::cos(a0), std::sin(a0)), d1(std::cos(a1), std::sin(a1));
    const float ri = r - 0.5f * width_px, ro = r + 0.5f * width_px;
    triangle(c + d0 * ri, c + d0 * ro, c + d1 * ro, color);
    triangle(c + d0 * ri, c + d1 * ro, c + d1 * ri, color);
  }
}

void Overlay::disc(const Eigen::Vector2f& c, float r, const Rgba& color) {
  const int n = std::clamp(int(r * 0.8f) + 8, 8, 96);
  for (int i = 0; i < n; ++i) {
    const float a0 = 6.2831853f * float(i) / float(n), a1 = 6.2831853f * float(i + 1) / float(n);
    triangle(c, c + r * Eigen::Vector2f(std::cos(a0), std::sin(a0)), c + r * Eigen::Vector2f(std::cos(a1), std::sin(a1)),
             color);
  }
}

float Overlay::text_width(const std::string& utf8, float size_px) const {
  return font_ ? font_->width(utf8, size_px) : 0.f;
}

float Overlay::text(float x, float y, const std::string& utf8, float size_px, const Rgba& color, Align align) {
  if (!font_) return 0.f;
  const float w = font_->width(utf8, size_px);
  if (align == Align::center) x -= 0.5f * w;
  if (align == Align::right) x -= w;
  const float s = size_px / Font::kBakePx;
  float pen = x;
  for (unsigned cp : decode_latin1(utf8)) {
    const Font::Glyph* g = font_->glyph(cp);
    const float x0 = pen + g->x0 * s, x1 = pen + g->x1 * s, y0 = y + g->y0 * s, y1 = y + g->y1 * s;
    if (x1 > x0) {
      push(x0, y0, g->u0, g->v0, color, 1);
      push(x1, y0, g->u1, g->v0, color, 1);
      push(x1, y1, g->u1, g->v1, color, 1);
      push(x0, y0, g->u0, g->v0, color, 1);
      push(x1, y1, g->u1, g->v1, color, 1);
      push(x0, y1, g->u0, g->v1, color, 1);
    }
    pen += g->advance * s;
  }
  return w;
}

float Overlay::outlined_text(float x, float y, const std::string& utf8, float size_px, const Rgba& color, Align align) {
  const Rgba shadow(0.f, 0.f, 0.f, 0.55f * color.w());
  const float o = std::max(1.f, size_px / 14.f);
  for (const auto& d : {Eigen::Vector2f(-o, 0), Eigen::Vector2f(o, 0), Eigen::Vector2f(0, -o), Eigen::Vector2f(0, o)})
    text(x + d.x(), y + d.y(), utf8, size_px, shadow, align);
  return text(x, y, utf8, size_px, color, align);
}

void Overlay::flush() {
  if (vertices_.empty()) return;
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  program_->use();
  program_->set("u_target", Eigen::Vector2f(float(width_), float(height_)));
  program_->set("u_atlas", 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, font_ ? font_->texture() : 0);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices_.size() * sizeof(Vertex)), vertices_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices_.size()));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  vertices_.clear();
}

}  // namespace telenano::render
