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

// One triangle over the target; each pixel the mean of its samples (what a
// box resolve of RGBA8 gives). Internal to the framebuffer, so kept here.
const char* const kResolveVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";
const char* const kResolveFragment = R"(#version 330 core
uniform sampler2DMS u_color;
uniform int u_samples;
out vec4 frag_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 sum = vec4(0.0);
  for (int i = 0; i < u_samples; ++i) sum += texelFetch(u_color, p, i);
  frag_color = sum / float(u_samples);
}
)";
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
    glGenTextures(1, &msaa_color_);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color_);
    glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples_, GL_RGBA8, width, height, GL_TRUE);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE, msaa_color_, 0);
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
  const GLuint rbs[] = {color_, depth_, msaa_depth_};
  glDeleteFramebuffers(2, fbos);
  glDeleteRenderbuffers(3, rbs);
  glDeleteTextures(1, &msaa_color_);
  glDeleteVertexArrays(1, &resolve_vao_);
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo());
  glViewport(0, 0, width_, height_);
}

// Draws the sample means into the single-sample target, leaving the state
// it touches as it was.
void Framebuffer::resolve() {
  if (!resolve_) {
    resolve_ = std::make_unique<Program>(kResolveVertex, kResolveFragment, "framebuffer resolve");
    glGenVertexArrays(1, &resolve_vao_);
  }
  GLint program = 0, vao = 0, active = 0, texture = 0, viewport[4] = {};
  glGetIntegerv(GL_CURRENT_PROGRAM, &program);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao);
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  glGetIntegerv(GL_VIEWPORT, viewport);
  const GLenum caps[] = {GL_DEPTH_TEST, GL_BLEND, GL_SCISSOR_TEST, GL_CULL_FACE, GL_STENCIL_TEST};
  GLboolean enabled[5];
  for (int i = 0; i < 5; ++i) {
    enabled[i] = glIsEnabled(caps[i]);
    glDisable(caps[i]);
  }
  glActiveTexture(GL_TEXTURE0);
  glGetIntegerv(GL_TEXTURE_BINDING_2D_MULTISAMPLE, &texture);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
  resolve_->use();
  resolve_->set("u_color", 0);
  resolve_->set("u_samples", samples_);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, msaa_color_);
  glBindVertexArray(resolve_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, GLuint(texture));
  glBindVertexArray(GLuint(vao));
  glUseProgram(GLuint(program));
  glActiveTexture(GLenum(active));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  for (int i = 0; i < 5; ++i)
    if (enabled[i]) glEnable(caps[i]);
}

core::Image Framebuffer::read_rgba() {
  if (samples_ > 1) resolve();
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
