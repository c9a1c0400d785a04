// Dear ImGui's OpenGL 3 renderer backend, as Debian ships its source, built
// against telenano's GL loader (glad) instead of its own GLX-only loader, so
// that one binary draws the UI in a GLFW window and in an offscreen context
// (BUILD-NOTES.md, "Dear ImGui from Debian").
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include <glad/gl.h>

#include "/usr/share/doc/libimgui-dev/examples/backends/imgui_impl_opengl3.cpp"
