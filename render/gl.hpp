// The one include for OpenGL in telenano: the glad loader generated at build
// time (GL 3.3 core + KHR_debug). Include it before any platform GL header.
#pragma once

#include <glad/gl.h>

#include <string>

namespace telenano::render {

// Load the GL entry points through `get_proc` (OSMesaGetProcAddress,
// eglGetProcAddress, glfwGetProcAddress). Needs a current context; throws
// std::runtime_error when the context is not at least GL 3.3 core.
void load_gl(GLADloadfunc get_proc);

// GL_RENDERER and GL_VERSION of the current context, e.g.
// "llvmpipe (LLVM 15.0.6, 256 bits)" / "4.5 (Core Profile) Mesa 22.3.6".
std::string gl_renderer();
std::string gl_version();

// Throws std::runtime_error naming `where` when glGetError reports an error.
void check_gl(const char* where);

}  // namespace telenano::render
