// The desktop window: GLFW (an X display is needed), a GL 3.3 core context
// loaded through glad (render/gl.hpp), and Dear ImGui on top with the GLFW
// and OpenGL 3 backends. One per process, on the UI thread.
#pragma once

#include <stdexcept>
#include <string>

#include "app/gui/style.hpp"
#include "physics/core/image.hpp"

struct GLFWwindow;

namespace telenano::app::gui {

// No display, GLFW could not start, or no GL 3.3 core context: the message
// says which (one line).
class NoDisplay : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "" when a display looks usable, else why not (checked before GLFW starts).
std::string display_problem();

class GuiWindow {
 public:
  GuiWindow(const std::string& title, int width, int height, bool vsync);
  ~GuiWindow();
  GuiWindow(const GuiWindow&) = delete;
  GuiWindow& operator=(const GuiWindow&) = delete;

  bool should_close() const;
  void request_close();
  // Events: wait at most timeout_s for one (0: poll).
  void poll_events(double timeout_s);
  // Backends' new frame (the caller then edits ImGuiIO and calls ImGui::NewFrame).
  void begin_frame();
  // ImGui::Render and draw it over a cleared default framebuffer.
  void render();
  // The back buffer just drawn, rows top-down, RGBA (call between render and swap).
  core::Image read_pixels() const;
  void swap();

  int framebuffer_width() const { return fb_width_; }
  int framebuffer_height() const { return fb_height_; }
  GLFWwindow* handle() const { return window_; }
  const Fonts& fonts() const { return fonts_; }
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  GLFWwindow* window_ = nullptr;
  int fb_width_ = 0, fb_height_ = 0;
  Fonts fonts_;
  std::string gl_renderer_;
  bool imgui_glfw_ = false, imgui_gl_ = false;
};

}  // namespace telenano::app::gui
