// An offscreen render target: colour (RGBA8) + depth/stencil, optionally
// multisampled (resolved into a plain FBO before reading back). The renderer
// draws into whichever framebuffer is bound, so a window's default
// framebuffer works the same way.
//
// The resolve is a small shader that averages the samples, not
// glBlitFramebuffer: on llvmpipe the blit JIT-compiles a resolve shader of
// its own on every run (~60 ms, out of Mesa's shader cache), while this
// one's compiled code is cached like the views' shaders.
#pragma once

#include <memory>

#include "physics/core/image.hpp"
#include "physics/core/no_copy.hpp"
#include "render/gl.hpp"
#include "render/shader.hpp"

namespace telenano::render {

class Framebuffer : core::NoCopy {
 public:
  // `samples` 0 or 1: no multisampling; 4 gives smooth edges (llvmpipe
  // supports it, at a cost in fill rate).
  Framebuffer(int width, int height, int samples = 0);
  ~Framebuffer();

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  // Bind for drawing and set the viewport to the whole target.
  void bind();
  // Resolve (when multisampled), wait for the GL and read the pixels back,
  // rows top-down.
  core::Image read_rgba();
  GLuint draw_fbo() const { return samples_ > 1 ? msaa_fbo_ : fbo_; }

 private:
  int width_, height_, samples_;
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;  // msaa_color_: a multisample texture
  GLuint resolve_vao_ = 0;
  std::unique_ptr<Program> resolve_;  // made on the first read
  void resolve();
};

}  // namespace telenano::render
