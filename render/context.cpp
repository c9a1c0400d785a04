#include "render/context.hpp"

#include <stdexcept>

#include "physics/core/error.hpp"

namespace telenano::render {

HeadlessBackend parse_headless_backend(const std::string& name) {
  if (name == "auto") return HeadlessBackend::automatic;
  if (name == "osmesa") return HeadlessBackend::osmesa;
  if (name == "egl") return HeadlessBackend::egl;
  throw InputError("unknown GL backend '" + name + "' (expected auto, osmesa or egl)");
}

std::unique_ptr<Context> create_headless_context(HeadlessBackend backend) {
  std::string osmesa_why, egl_why;
  if (backend != HeadlessBackend::egl)
    if (auto c = create_osmesa_context(osmesa_why)) return c;
  if (backend != HeadlessBackend::osmesa)
    if (auto c = create_egl_context(egl_why)) return c;
  std::string why;
  if (!osmesa_why.empty()) why += "OSMesa: " + osmesa_why;
  if (!egl_why.empty()) why += std::string(why.empty() ? "" : "; ") + "EGL: " + egl_why;
  throw std::runtime_error("no offscreen OpenGL 3.3 core context (" + why + ")");
}

#ifndef TELENANO_HAVE_EGL
std::unique_ptr<Context> create_egl_context(std::string& why_not) {
  why_not = "built without EGL";
  return nullptr;
}
#endif

}  // namespace telenano::render
