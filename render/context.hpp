// GL contexts behind one interface. The renderer draws into its own
// framebuffer objects and never touches the default framebuffer, so the
// same renderer runs in an offscreen context (OSMesa core 3.3, EGL
// surfaceless) and in a window (GLFW, implemented by the app).
#pragma once

#include <memory>
#include <string>

namespace telenano::render {

class Context {
 public:
  virtual ~Context() = default;
  // Make this context current on the calling thread.
  virtual void make_current() = 0;
  // "osmesa", "egl-surfaceless", "glfw", ...
  virtual std::string backend() const = 0;
};

enum class HeadlessBackend { automatic, osmesa, egl };

// Parse "auto" | "osmesa" | "egl" (telenano::InputError otherwise).
HeadlessBackend parse_headless_backend(const std::string& name);

// An offscreen GL 3.3 core context, made current and with the GL entry
// points loaded. `automatic` tries OSMesa first (always there on Debian 12,
// and what CI uses), then EGL surfaceless (what newer Mesa keeps).
// Throws std::runtime_error with every backend's reason when none works.
std::unique_ptr<Context> create_headless_context(HeadlessBackend backend = HeadlessBackend::automatic);

// Refuses (telenano::InputError, naming the limit) when the address-space
// limit (ulimit -v) leaves less than a GL context needs: under it Mesa
// crashes instead of failing. Nothing to check without a limit. Called by
// create_headless_context; the desktop app calls it before its window.
void check_gl_address_space();

// The individual backends (nullptr + reason when unavailable).
std::unique_ptr<Context> create_osmesa_context(std::string& why_not);
std::unique_ptr<Context> create_egl_context(std::string& why_not);

}  // namespace telenano::render
