#include "render/framebuffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace telenano::render {

namespace {
void check_complete(const char* which) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("framebuffer (") + which + ") incomplete: 0x" + std::to_string(status));
}
}  // namespace

Framebuffer::Framebuffer(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples > 1 ? samples : 0) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width < 1 || height < 1 || width > max_size || height > max_size)
    throw std::runtime_error("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is outside 1.." + std::to_string(max_size));
  if (samples_ > 1) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples_ = std::min(samples_, int(max_samples));
    if (samples_ < 2) samples_ = 0;
  }
  // The single-sample target (what read_rgba reads).
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  check_complete("resolve");
  // The multisampled target drawn into.
  if (samples_ > 1) {
    glGenFramebuffers(1, &msaa_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glGenRenderbuffers(1, &msaa_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH24_STENCIL8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    check_complete("multisample");
  }
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  check_gl("Framebuffer");
}

Framebuffer::~Framebuffer() {
  const GLuint fbos[] = {fbo_, msaa_fbo_};
  const GLuint rbs[] = {color_, depth_, msaa_color_, msaa_depth_};
  glDeleteFramebuffers(2, fbos);
  glDeleteRenderbuffers(4, rbs);
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo());
  glViewport(0, 0, width_, height_);
}

core::Image Framebuffer::read_rgba() {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  core::Image image(width_, height_, 4);
  std::vector<std::uint8_t> bottom_up(image.pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  check_gl("Framebuffer::read_rgba");
  // GL rows come bottom-up (BUILD-NOTES.md): flip.
  const std::size_t row = std::size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&image.pixels[std::size_t(y) * row], &bottom_up[std::size_t(height_ - 1 - y) * row], row);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo());
  return image;
}

}  // namespace telenano::render
