#include "app/gui/script.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <map>
#include <sstream>

#include "app/cli/cli_args.hpp"
#include "app/gui/script_actions.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"

namespace telenano::app::gui {

namespace {

int key_code(const std::string& name) {
  static const std::map<std::string, int> named = {
      {"up", GLFW_KEY_UP},       {"down", GLFW_KEY_DOWN},   {"left", GLFW_KEY_LEFT}, {"right", GLFW_KEY_RIGHT},
      {"space", GLFW_KEY_SPACE}, {"enter", GLFW_KEY_ENTER}, {"escape", GLFW_KEY_ESCAPE}, {"tab", GLFW_KEY_TAB},
      {"pageup", GLFW_KEY_PAGE_UP}, {"pagedown", GLFW_KEY_PAGE_DOWN}};
  if (auto it = named.find(name); it != named.end()) return it->second;
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
  return -1;
}

int button_of(const std::string& s) { return s == "right" ? 1 : 0; }

bool is_button(const std::string& s) { return s == "left" || s == "right"; }

// Argument-count rules per command: {min, max}.
const std::map<std::string, std::pair<std::size_t, std::size_t>>& arity() {
  static const std::map<std::string, std::pair<std::size_t, std::size_t>> a = {
      {"wait", {1, 1}},  {"frames", {1, 1}}, {"move", {1, 3}},       {"click", {1, 4}}, {"down", {0, 1}},
      {"up", {0, 1}},    {"drag", {6, 7}},   {"until", {2, 2}},   {"wheel", {1, 4}},      {"key", {1, 2}},   {"do", {1, 65}},
      {"screenshot", {1, 1}}, {"quit", {0, 0}}};
  return a;
}

}  // namespace

std::vector<ScriptStep> parse_script(const std::string& text, const std::string& origin) {
  std::vector<ScriptStep> steps;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptStep step;
    step.line = number;
    if (!(words >> step.op)) continue;
    for (std::string w; words >> w;) step.args.push_back(w);
    const auto where = origin + ":" + std::to_string(number) + ": ";
    const auto rule = arity().find(step.op);
    if (rule == arity().end())
      throw InputError(where + "unknown command '" + step.op +
                       "' (wait, frames, move, click, down, up, drag, wheel, key, until, do, screenshot, quit)");
    if (step.args.size() < rule->second.first || step.args.size() > rule->second.second)
      throw InputError(where + "'" + step.op + "' takes " + std::to_string(rule->second.first) + " to " +
                       std::to_string(rule->second.second) + " arguments");
    // Numbers where numbers belong (widget names start with '@').
    auto need_number = [&](std::size_t i) {
      if (i < step.args.size() && !parse_double(step.args[i]))
        throw InputError(where + "'" + step.args[i] + "' is not a number");
    };
    if (step.op == "wait" || step.op == "frames") need_number(0);
    if (step.op == "move" || step.op == "click") {
      const bool widget = step.args[0][0] == '@';
      const std::size_t numbers = widget ? std::min<std::size_t>(2, step.args.size() - 1) : 2;
      if (!widget && step.args.size() < 2) throw InputError(where + "'" + step.op + "' needs X Y or @WIDGET");
      for (std::size_t i = 0; i < numbers; ++i)
        if (!(step.op == "click" && i + (widget ? 1 : 0) < step.args.size() && is_button(step.args[i + (widget ? 1 : 0)])))
          need_number(i + (widget ? 1 : 0));
    }
    if (step.op == "drag") {
      if (step.args[0][0] != '@') throw InputError(where + "drag needs @WIDGET");
      for (std::size_t i = 1; i <= 5; ++i) need_number(i);
    }
    if (step.op == "wheel") need_number(0);
    if (step.op == "until") need_number(1);
    if (step.op == "key") {
      if (key_code(step.args[0]) < 0) throw InputError(where + "unknown key '" + step.args[0] + "'");
      need_number(1);
    }
    if ((step.op == "down" || step.op == "up") && !step.args.empty() && !is_button(step.args[0]))
      throw InputError(where + "button must be left or right");
    // An action's arguments by its row in app/gui/script_actions.cpp.
    if (step.op == "do")
      if (const std::string why = check_action(step.args[0], {step.args.begin() + 1, step.args.end()}); !why.empty())
        throw InputError(where + why);
    steps.push_back(std::move(step));
  }
  return steps;
}

std::vector<ScriptStep> read_script(const std::string& path) {
  // A regular file only (a FIFO would block the window), and no larger than a script can need.
  return parse_script(core::read_input_text(path, 1u << 20, "script"), path);
}

void ScriptPlayer::fail(const ScriptStep& step, const std::string& why) {
  error_ = "script line " + std::to_string(step.line) + " (" + step.op + "): " + why;
  next_ = steps_.size();
  busy_ = false;
}

bool ScriptPlayer::resolve(const std::vector<std::string>& args, std::size_t at, const ScriptHooks& hooks, ImVec2& out) {
  if (at >= args.size()) return true;
  if (args[at][0] == '@') {
    const auto rect = hooks.find_widget ? hooks.find_widget(args[at].substr(1)) : std::nullopt;
    if (!rect) return false;
    float fx = 0.5f, fy = 0.5f;
    if (at + 1 < args.size())
      if (auto v = parse_double(args[at + 1])) fx = float(*v);
    if (at + 2 < args.size())
      if (auto v = parse_double(args[at + 2])) fy = float(*v);
    out = {rect->x + fx * (rect->z - rect->x), rect->y + fy * (rect->w - rect->y)};
    return true;
  }
  out = {float(*parse_double(args[at])), float(*parse_double(args[at + 1]))};
  return true;
}

bool ScriptPlayer::start(const ScriptStep& s, double now, ImGuiIO& io, const ScriptHooks& hooks) {
  const auto& a = s.args;
  if (s.op == "wait") {
    busy_ = true, until_s_ = now + *parse_double(a[0]);
  } else if (s.op == "frames") {
    frames_left_ = int(*parse_double(a[0]));
    busy_ = frames_left_ > 0, until_s_ = 1e300;
  } else if (s.op == "move") {
    if (!resolve(a, 0, hooks, mouse_)) return fail(s, "no widget " + a[0]), false;
  } else if (s.op == "click") {
    if (!resolve(a, 0, hooks, mouse_)) return fail(s, "no widget " + a[0]), false;
    button_ = is_button(a.back()) ? button_of(a.back()) : 0;
    mouse_down_[button_] = true;
    busy_ = true, busy_op_ = "click", frames_left_ = 1;
  } else if (s.op == "down" || s.op == "up") {
    mouse_down_[a.empty() ? 0 : button_of(a[0])] = s.op == "down";
  } else if (s.op == "drag") {
    const auto rect = hooks.find_widget ? hooks.find_widget(a[0].substr(1)) : std::nullopt;
    if (!rect) return fail(s, "no widget " + a[0]), false;
    auto at = [&](double fx, double fy) {
      return ImVec2{rect->x + float(fx) * (rect->z - rect->x), rect->y + float(fy) * (rect->w - rect->y)};
    };
    from_ = at(*parse_double(a[1]), *parse_double(a[2]));
    to_ = at(*parse_double(a[3]), *parse_double(a[4]));
    button_ = a.size() > 6 ? button_of(a[6]) : 0;
    mouse_ = from_;
    mouse_down_[button_] = true;
    busy_ = true, busy_op_ = "drag", begin_s_ = now, until_s_ = now + *parse_double(a[5]);
    frames_left_ = 1;  // at least one frame pressed at the start point
  } else if (s.op == "wheel") {
    if (a.size() > 1 && !resolve(a, 1, hooks, mouse_)) return fail(s, "no widget " + a[1]), false;
    io.MouseWheel += float(*parse_double(a[0]));
  } else if (s.op == "key") {
    key_ = key_code(a[0]);
    io.KeysDown[key_] = true;
    busy_ = true, busy_op_ = "key";
    if (a.size() > 1) until_s_ = now + *parse_double(a[1]), frames_left_ = 0;
    else until_s_ = now, frames_left_ = 1;
  } else if (s.op == "until") {
    busy_ = true, busy_op_ = "until", until_name_ = a[0], until_s_ = now + *parse_double(a[1]);
  } else if (s.op == "do") {
    const std::vector<std::string> rest(a.begin() + 1, a.end());
    const std::string why = hooks.action ? hooks.action(a[0], rest) : "no actions";
    if (!why.empty()) return fail(s, why), false;
  } else if (s.op == "screenshot") {
    if (hooks.screenshot) hooks.screenshot(a[0]);
    busy_ = true, frames_left_ = 1;  // the capture happens at the end of this frame
  } else if (s.op == "quit") {
    if (hooks.quit) hooks.quit();
    next_ = steps_.size();
  }
  return true;
}

bool ScriptPlayer::apply(double now, ImGuiIO& io, const ScriptHooks& hooks) {
  // The running step.
  if (busy_) {
    const ScriptStep& s = steps_[next_ - 1];
    if (busy_op_ == "drag") {
      if (frames_left_ > 0) {
        --frames_left_;
      } else {
        const double span = std::max(until_s_ - begin_s_, 1e-9);
        const float u = float(std::clamp((now - begin_s_) / span, 0.0, 1.0));
        mouse_ = {from_.x + u * (to_.x - from_.x), from_.y + u * (to_.y - from_.y)};
        if (now >= until_s_) {
          mouse_ = to_;
          busy_op_ = "release";
          frames_left_ = 1;  // one frame at the end point, still pressed
        }
      }
    } else if (busy_op_ == "release") {
      if (frames_left_-- <= 0) mouse_down_[button_] = false, busy_ = false;
    } else if (busy_op_ == "click") {
      if (frames_left_-- <= 0) mouse_down_[button_] = false, busy_ = false;
    } else if (busy_op_ == "until") {
      if (hooks.condition && hooks.condition(until_name_)) {
        busy_ = false;
      } else if (now >= until_s_) {
        fail(s, "'" + until_name_ + "' did not come within " + s.args[1] + " s");
        busy_op_.clear();
        return false;
      }
    } else if (busy_op_ == "key") {
      if (frames_left_ > 0) --frames_left_;
      else if (now >= until_s_) io.KeysDown[key_] = false, busy_ = false;
    } else if (frames_left_ > 0) {
      if (--frames_left_ == 0) busy_ = false;
    } else if (now >= until_s_) {
      busy_ = false;
    }
    (void)s;
    if (busy_op_.empty() || !busy_) busy_op_.clear();
  }
  // Start steps until one takes time.
  while (!busy_ && next_ < steps_.size()) {
    const ScriptStep& s = steps_[next_++];
    if (!start(s, now, io, hooks)) break;
  }
  io.MousePos = mouse_;
  io.MouseDown[0] = mouse_down_[0];
  io.MouseDown[1] = mouse_down_[1];
  return !done();
}

}  // namespace telenano::app::gui
