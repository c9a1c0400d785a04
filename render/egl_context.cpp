// EGL on Mesa's surfaceless platform: a core 3.3 context with no surface,
// no X server and no OSMesa (BUILD-NOTES.md). Drawing goes to FBOs.
#include "render/gl.hpp"
// glad first, then the platform headers.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>

#include "render/context.hpp"

namespace telenano::render {

namespace {

class EglContext final : public Context {
 public:
  EglContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  bool bind() { return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE; }
  void make_current() override { bind(); }
  std::string backend() const override { return "egl-surfaceless"; }

 private:
  EGLDisplay display_;
  EGLContext context_;
};

GLADapiproc egl_proc(const char* name) { return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name)); }

}  // namespace

std::unique_ptr<Context> create_egl_context(std::string& why_not) {
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client_ext || !std::strstr(client_ext, "EGL_MESA_platform_surfaceless")) {
    why_not = "EGL_MESA_platform_surfaceless is not offered";
    return nullptr;
  }
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) {
    why_not = "eglGetPlatformDisplayEXT is missing";
    return nullptr;
  }
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
    why_not = "eglInitialize failed on the surfaceless platform";
    return nullptr;
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(display, config_attribs, &config, 1, &count);
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why_not = "eglBindAPI(EGL_OPENGL_API) failed";
    eglTerminate(display);
    return nullptr;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                        context_attribs);
  if (context == EGL_NO_CONTEXT) {
    why_not = "eglCreateContext failed for a core 3.3 profile";
    eglTerminate(display);
    return nullptr;
  }
  auto result = std::make_unique<EglContext>(display, context);
  if (!result->bind()) {
    why_not = "eglMakeCurrent without a surface failed";
    return nullptr;
  }
  try {
    load_gl(egl_proc);
  } catch (const std::exception& e) {
    why_not = e.what();
    return nullptr;
  }
  return result;
}

}  // namespace telenano::render
