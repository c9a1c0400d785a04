#include "render/context.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "physics/core/error.hpp"

namespace telenano::render {

HeadlessBackend parse_headless_backend(const std::string& name) {
  if (name == "auto") return HeadlessBackend::automatic;
  if (name == "osmesa") return HeadlessBackend::osmesa;
  if (name == "egl") return HeadlessBackend::egl;
  throw InputError("unknown GL backend '" + name + "' (expected auto, osmesa or egl)");
}

namespace {

// Address space an offscreen context takes beyond the loaded program: Mesa's
// llvmpipe, its JIT-compiled shaders and a 1280x800 4x-MSAA picture peaked
// 121 MiB over telenano-render's start (279 -> 400 MB, one malloc arena;
// Debian 12, 2026-12), with a margin for larger pictures. Under less, Mesa
// crashes inside shader compilation (SIGSEGV) instead of reporting.
constexpr std::uint64_t kContextAddressSpaceBytes = std::uint64_t(160) << 20;

}  // namespace

void check_gl_address_space() {
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return;
  std::uint64_t pages = 0;
  std::ifstream("/proc/self/statm") >> pages;  // first field: the whole address space, in pages
  const std::uint64_t used = pages * std::uint64_t(::sysconf(_SC_PAGESIZE)), limit = lim.rlim_cur;
  const std::uint64_t left = limit > used ? limit - used : 0;
  if (left >= kContextAddressSpaceBytes) return;
  throw InputError("not enough address space for the offscreen OpenGL renderer: the limit (ulimit -v " +
                   std::to_string(limit >> 10) + ") leaves " + std::to_string(left >> 20) + " MiB, it needs about " +
                   std::to_string(kContextAddressSpaceBytes >> 20) + " MiB more; raise the limit");
}

std::unique_ptr<Context> create_headless_context(HeadlessBackend backend) {
  check_gl_address_space();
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
