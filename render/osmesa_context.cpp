// OSMesa with a core 3.3 profile (BUILD-NOTES.md: llvmpipe gives 4.5 core).
// The OSMesa colour buffer is only a token 16x16: everything is drawn into
// framebuffer objects and read back from there.
#include "render/gl.hpp"
// glad first, then the platform header.
#include <GL/osmesa.h>

#include <vector>

#include "render/context.hpp"

namespace telenano::render {

namespace {

class OsmesaContext final : public Context {
 public:
  explicit OsmesaContext(OSMesaContext ctx) : ctx_(ctx), buffer_(16 * 16 * 4) {}
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  bool bind() { return OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16) == GL_TRUE; }
  void make_current() override { bind(); }
  std::string backend() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_;
  std::vector<unsigned char> buffer_;
};

GLADapiproc osmesa_proc(const char* name) { return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name)); }

}  // namespace

std::unique_ptr<Context> create_osmesa_context(std::string& why_not) {
  const int attribs[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS,   24, OSMESA_STENCIL_BITS,
                         8,                   OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) {
    why_not = "OSMesaCreateContextAttribs failed for a core 3.3 profile";
    return nullptr;
  }
  auto context = std::make_unique<OsmesaContext>(ctx);
  if (!context->bind()) {
    why_not = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  try {
    load_gl(osmesa_proc);
  } catch (const std::exception& e) {
    why_not = e.what();
    return nullptr;
  }
  return context;
}

}  // namespace telenano::render
