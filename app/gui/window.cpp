#include "app/gui/window.hpp"

#include "render/gl.hpp"  // glad first, before GLFW's own GL header

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdlib>

#include "render/context.hpp"

namespace telenano::app::gui {

namespace {
std::string g_glfw_error;
void on_glfw_error(int code, const char* description) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "?");
}
}  // namespace

std::string display_problem() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!x || !*x) && (!wayland || !*wayland)) return "no display (DISPLAY is not set)";
  return "";
}

GuiWindow::GuiWindow(const std::string& title, int width, int height, bool vsync) {
  if (const std::string why = display_problem(); !why.empty()) throw NoDisplay(why);
  render::check_gl_address_space();  // under ulimit -v Mesa would crash, not fail
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw NoDisplay("cannot open the display " + std::string(std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") +
                                   (g_glfw_error.empty() ? "" : " (" + g_glfw_error + ")"));
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = g_glfw_error;
    glfwTerminate();
    throw NoDisplay("no OpenGL 3.3 core window on this display" + (why.empty() ? "" : " (" + why + ")"));
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(vsync ? 1 : 0);
  try {
    render::load_gl(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress));
  } catch (const std::exception& e) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw NoDisplay(std::string("OpenGL: ") + e.what());
  }
  gl_renderer_ = render::gl_renderer();

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is computed, not remembered
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  apply_style();
  fonts_ = load_fonts();
  imgui_glfw_ = ImGui_ImplGlfw_InitForOpenGL(window_, true);
  imgui_gl_ = ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!imgui_glfw_ || !imgui_gl_) throw NoDisplay("Dear ImGui could not start its GLFW/OpenGL 3 backends");
  glfwGetFramebufferSize(window_, &fb_width_, &fb_height_);
}

GuiWindow::~GuiWindow() {
  if (imgui_gl_) ImGui_ImplOpenGL3_Shutdown();
  if (imgui_glfw_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool GuiWindow::should_close() const { return glfwWindowShouldClose(window_); }
void GuiWindow::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void GuiWindow::poll_events(double timeout_s) {
  if (timeout_s > 0) glfwWaitEventsTimeout(timeout_s);
  else glfwPollEvents();
}

void GuiWindow::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  glfwGetFramebufferSize(window_, &fb_width_, &fb_height_);
}

void GuiWindow::render() {
  ImGui::Render();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_width_, fb_height_);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.08f, 0.09f, 0.10f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

core::Image GuiWindow::read_pixels() const {
  core::Image image(fb_width_, fb_height_, 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rows(image.pixels.size());
  glReadPixels(0, 0, fb_width_, fb_height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // GL rows are bottom-up.
  const std::size_t stride = std::size_t(fb_width_) * 4;
  for (int y = 0; y < fb_height_; ++y)
    std::copy_n(rows.data() + std::size_t(fb_height_ - 1 - y) * stride, stride, image.pixels.data() + std::size_t(y) * stride);
  for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;
  return image;
}

void GuiWindow::swap() { glfwSwapBuffers(window_); }

}  // namespace telenano::app::gui
