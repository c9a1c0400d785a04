// ImGui frames without a window (ImGui runs with no backend: a display
// size, a built font atlas, NewFrame/Render), with mouse input set on
// ImGuiIO as the backend would. One context per test.
#pragma once

#include <imgui.h>

#include <functional>

namespace telenano::test {

class ImGuiFrames {
 public:
  ImGuiFrames() {
    ctx_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = {1200, 800};
    io.DeltaTime = 1.f / 60;
    io.IniFilename = nullptr;
    unsigned char* pixels;
    int w, h;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~ImGuiFrames() { ImGui::DestroyContext(ctx_); }
  ImGuiFrames(const ImGuiFrames&) = delete;
  ImGuiFrames& operator=(const ImGuiFrames&) = delete;
  // One frame around `body`, in a window filling the display.
  void frame(const std::function<void()>& body) {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize({1200, 800});
    ImGui::Begin("test", nullptr, ImGuiWindowFlags_NoDecoration);
    body();
    ImGui::End();
    ImGui::Render();
  }
  ImGuiIO& io() { return ImGui::GetIO(); }

 private:
  ImGuiContext* ctx_;
};

}  // namespace telenano::test
