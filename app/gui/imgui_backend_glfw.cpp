// Dear ImGui's GLFW platform backend, as Debian ships its source (built here
// with the same compiler flags as the OpenGL 3 backend beside it).
#include "/usr/share/doc/libimgui-dev/examples/backends/imgui_impl_glfw.cpp"
