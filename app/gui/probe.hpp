// What the window tests (and the user guide's scripts) can ask of a frame:
// the screen rectangles of named widgets and the readouts shown, written as
// JSON beside every scripted screenshot. Scripts address widgets by these
// names (`click @record`).
#pragma once

#include <imgui.h>

#include <map>
#include <optional>
#include <string>

#include "physics/core/json.hpp"

namespace telenano::app::gui {

class UiProbe {
 public:
  // Start a frame: the previous frame's rectangles stay readable by find().
  void begin_frame() {
    last_rects_ = std::move(rects_);
    rects_.clear();
  }
  void rect(const std::string& name, const ImVec4& r) { rects_[name] = r; }
  // The rectangle of the last item drawn.
  void item(const std::string& name) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    rect(name, {a.x, a.y, b.x, b.y});
  }
  void value(const std::string& name, json::Value v) { values_[name] = std::move(v); }
  std::optional<ImVec4> find(const std::string& name) const {
    if (auto it = rects_.find(name); it != rects_.end()) return it->second;
    if (auto it = last_rects_.find(name); it != last_rects_.end()) return it->second;
    return std::nullopt;
  }
  json::Value to_json() const {
    json::Value rects = json::Object{};
    for (const auto& [name, r] : rects_.empty() ? last_rects_ : rects_)
      rects[name] = json::Array{double(r.x), double(r.y), double(r.z), double(r.w)};
    json::Value values = json::Object{};
    for (const auto& [name, v] : values_) values[name] = v;
    json::Value out;
    out["widgets"] = rects;
    out["values"] = values;
    return out;
  }

 private:
  std::map<std::string, ImVec4> rects_, last_rects_;
  std::map<std::string, json::Value> values_;
};

}  // namespace telenano::app::gui
