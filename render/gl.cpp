#include "render/gl.hpp"

#include <stdexcept>

namespace telenano::render {

void load_gl(GLADloadfunc get_proc) {
  const int version = gladLoadGL(get_proc);
  if (version == 0) throw std::runtime_error("could not load the OpenGL entry points");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33)
    throw std::runtime_error("OpenGL 3.3 core is needed; the context offers " + gl_version());
}

namespace {
std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("unknown");
}
}  // namespace

std::string gl_renderer() { return gl_string(GL_RENDERER); }
std::string gl_version() { return gl_string(GL_VERSION); }

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  // Drain the remaining flags so the next check starts clean.
  while (glGetError() != GL_NO_ERROR) {
  }
  throw std::runtime_error(std::string("OpenGL error 0x") + "0123456789abcdef"[(e >> 12) & 15] +
                           "0123456789abcdef"[(e >> 8) & 15] + "0123456789abcdef"[(e >> 4) & 15] +
                           "0123456789abcdef"[e & 15] + " in " + where);
}

}  // namespace telenano::render
