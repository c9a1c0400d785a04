// Scripted input for the window (`telenano gui --script FILE`): tests and
// the user guide's screenshots drive the real window through the same ImGui
// input path the mouse and keyboard use (the player writes ImGuiIO after the
// GLFW backend has, each frame). One command a line, '#' starts a comment:
//
//   wait S                     let S seconds pass (the app keeps running)
//   frames N                   let N frames pass
//   move X Y | move @W [FX FY] put the mouse at window pixel (X, Y), or at
//                              the fraction (FX, FY) of widget W's rectangle
//                              (default its centre; widgets: see --list-widgets)
//   click X Y | click @W [FX FY] [left|right]
//   down [left|right] / up [left|right]
//   drag @W FX0 FY0 FX1 FY1 S [left|right]   press, move over S seconds, release
//   wheel DY [@W [FX FY]]      scroll (positive: away from the user)
//   key NAME [S]               hold a key (up, down, left, right, space, enter,
//                              escape, tab, a-z, 0-9) for S seconds (default one frame)
//   until NAME S               wait until the app's readout NAME is true or
//                              non-zero (e.g. contact), failing after S seconds
//   do ACTION [ARGS...]        an app action (mode, scenario, record, replay,
//                              open, follow, finger, reset-faults, set ...;
//                              app/gui/script_actions.hpp checks their arguments)
//   screenshot FILE.png        the window as PNG, plus FILE.json (widgets, readouts)
//   quit                       close the window (exit status 0)
#pragma once

#include <imgui.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace telenano::app::gui {

struct ScriptStep {
  std::string op;
  std::vector<std::string> args;
  int line = 0;
};

// telenano::InputError naming `origin` and the line ("FILE:LINE: why") for
// an unknown command or action, or a malformed argument: numbers are read
// as strictly as the command line reads them (the whole word, finite,
// within the action's bounds).
std::vector<ScriptStep> parse_script(const std::string& text, const std::string& origin);
std::vector<ScriptStep> read_script(const std::string& path);

struct ScriptHooks {
  // The rectangle of a named widget in the last frame (nullopt: none such).
  std::function<std::optional<ImVec4>(const std::string&)> find_widget;
  // `do ACTION ARGS...` and `screenshot FILE`; return "" or why it failed.
  std::function<std::string(const std::string&, const std::vector<std::string>&)> action;
  std::function<void(const std::string& path)> screenshot;
  // `until NAME`: whether the readout NAME is true (or non-zero) now.
  std::function<bool(const std::string&)> condition;
  std::function<void()> quit;
};

class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptStep> steps) : steps_(std::move(steps)) {}

  // Once per frame, after the platform backend's NewFrame and before
  // ImGui::NewFrame. Runs every step that is due; false once finished.
  // A failing step (unknown widget, failed action) ends the script with error().
  bool apply(double now_s, ImGuiIO& io, const ScriptHooks& hooks);
  bool done() const { return next_ >= steps_.size() && !busy_; }
  const std::string& error() const { return error_; }
  std::size_t steps_done() const { return next_; }

 private:
  bool resolve(const std::vector<std::string>& args, std::size_t at, const ScriptHooks& hooks, ImVec2& out);
  bool start(const ScriptStep& step, double now_s, ImGuiIO& io, const ScriptHooks& hooks);
  void fail(const ScriptStep& step, const std::string& why);

  std::vector<ScriptStep> steps_;
  std::size_t next_ = 0;
  // The running step (waits, drags, held keys, clicks over two frames).
  bool busy_ = false;
  std::string busy_op_, until_name_;
  double until_s_ = 0, begin_s_ = 0;
  int frames_left_ = 0, button_ = 0, key_ = -1;
  ImVec2 mouse_{0, 0}, from_{0, 0}, to_{0, 0};
  bool mouse_down_[2] = {false, false};
  std::string error_;
};

}  // namespace telenano::app::gui
