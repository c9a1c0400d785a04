// 2-D drawing on top of a view, in pixels of the render target (x right,
// y down, origin top-left): filled shapes, lines of any width, circles and
// text. Everything is batched into one vertex buffer and drawn by flush().
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "physics/core/no_copy.hpp"
#include "render/font.hpp"
#include "render/gl.hpp"
#include "render/shader.hpp"

namespace telenano::render {

using Rgba = Eigen::Vector4f;  // straight alpha, 0..1

enum class Align { left, center, right };

class Overlay : core::NoCopy {
 public:
  Overlay(const std::string& shaders_dir, const Font* font);
  ~Overlay();

  // Start a batch for a target of this size (pixels).
  void begin(int target_width, int target_height);
  void triangle(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, const Rgba& color);
  void rect(float x0, float y0, float x1, float y1, const Rgba& color);
  void line(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float width_px, const Rgba& color);
  void polyline(const std::vector<Eigen::Vector2f>& points, float width_px, const Rgba& color);
  void circle(const Eigen::Vector2f& center, float radius_px, float width_px, const Rgba& color);
  void disc(const Eigen::Vector2f& center, float radius_px, const Rgba& color);
  // Text with its baseline at y; returns the width drawn. No font: nothing.
  float text(float x, float y, const std::string& utf8, float size_px, const Rgba& color, Align align = Align::left);
  // Text with a dark outline, readable over any image.
  float outlined_text(float x, float y, const std::string& utf8, float size_px, const Rgba& color,
                      Align align = Align::left);
  float text_width(const std::string& utf8, float size_px) const;
  bool has_font() const { return font_ != nullptr; }
  // Draw the batch (blending on, depth test off) and empty it.
  void flush();

 private:
  struct Vertex {
    float x, y, u, v, r, g, b, a, textured;
  };
  void push(float x, float y, float u, float v, const Rgba& c, float textured);
  const Font* font_;
  std::unique_ptr<Program> program_;
  GLuint vao_ = 0, vbo_ = 0;
  int width_ = 1, height_ = 1;
  std::vector<Vertex> vertices_;
};

}  // namespace telenano::render
