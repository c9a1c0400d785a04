// A render target that is a texture: colour (RGBA8) with a depth/stencil
// buffer, drawn into by the renderer and then shown as an image by a UI
// (the desktop app's views are one such texture in an ImGui window). Unlike
// render::Framebuffer (fixed size, read back to the CPU), it is resized in
// place and its pixels stay on the GPU.
#pragma once

#include "physics/core/no_copy.hpp"

namespace telenano::render {

class TextureTarget : core::NoCopy {
 public:
  TextureTarget() = default;
  ~TextureTarget();
  // (Re)allocate when the size changes; binds the framebuffer for drawing and
  // sets the viewport to the whole target. std::runtime_error when the GL
  // cannot complete the framebuffer.
  void bind(int width, int height);
  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void release();
  unsigned fbo_ = 0, texture_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace telenano::render
