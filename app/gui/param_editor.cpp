#include "app/gui/param_editor.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace fs = std::filesystem;

ParamEditor::ParamEditor(std::string presets_dir) : presets_dir_(std::move(presets_dir)) {}

std::vector<std::string> ParamEditor::preset_names() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(presets_dir_, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".json") names.push_back(it->path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string ParamEditor::reload(const json::Value& doc, const std::string& origin, physics::ParamOverrides overrides) {
  try {
    physics::Params p = physics::params_from_json(doc, origin, overrides);
    p.origin = origin;
    params_ = std::move(p);
    base_doc_ = doc;
    origin_ = origin;
    overrides_ = std::move(overrides);
    dirty_ = true;
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string ParamEditor::load_preset(const std::string& name) {
  const std::string path = presets_dir_ + "/" + name + ".json";
  std::string why = load_file(path);
  if (why.empty()) source_name_ = name;
  return why;
}

std::string ParamEditor::load_file(const std::string& path, const physics::ParamOverrides& overrides) {
  try {
    const json::Value doc = json::parse_file(path);
    std::string why = reload(doc, path, overrides);
    if (why.empty()) {
      source_name_ = fs::path(path).filename().string();
      editing_.clear();
      errors_.clear();
    }
    return why;
  } catch (const FileError& e) {
    return e.what();
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string ParamEditor::set_value(const std::string& key, const std::string& text) {
  try {
    // The key's own schema row first (type, bounds), then the whole set
    // (derived defaults and cross-checks) with this value on top.
    const physics::RawParam raw = physics::raw_param_from_text(key, text, "editor");
    physics::validate_param(raw);
    physics::ParamOverrides next = overrides_;
    next.erase(std::remove_if(next.begin(), next.end(), [&](const physics::RawParam& r) { return r.key == key; }),
               next.end());
    next.push_back(raw);
    const std::string why = reload(base_doc_, origin_, std::move(next));
    if (!why.empty()) return why;
    errors_.erase(key);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string ParamEditor::save(const std::string& path) const {
  json::Value doc = physics::params_to_json(params_);
  if (!doc.find("preset") || doc.find("preset")->as_string().empty()) doc["preset"] = fs::path(path).stem().string();
  try {
    core::write_file_atomically(path, doc.dump_pretty() + "\n");
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

std::string ParamEditor::value_text(const physics::ParamSpec& spec) const {
  const double v = spec.get(params_);
  if (!spec.choices.empty()) return spec.choices[std::size_t(v)];
  return json::format_number(v);
}

bool ParamEditor::draw(FileBrowser& browser) {
  bool apply = false;
  // Presets, load, save, apply.
  ImGui::TextDisabled("set:");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(170);
  if (ImGui::BeginCombo("##preset", source_name_.c_str())) {
    for (const auto& name : preset_names())
      if (ImGui::Selectable(name.c_str(), name == source_name_)) message_ = load_preset(name);
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Load...")) {
    browser.open(FileBrowser::Mode::open, "Load a parameter set", presets_dir_, {".json"});
    browser_for_save_ = false, browser_mine_ = true;
  }
  ImGui::SameLine();
  if (ImGui::Button("Save...")) {
    browser.open(FileBrowser::Mode::save, "Save the parameter set", "out", {".json"}, "params.json");
    browser_for_save_ = true, browser_mine_ = true;
  }
  ImGui::SameLine();
  if (!dirty_) ImGui::BeginDisabled();
  if (ImGui::Button("Apply (restart session)")) apply = true;
  if (!dirty_) ImGui::EndDisabled();
  if (browser_mine_ && browser.is_open()) {
    if (auto path = browser.draw()) {
      message_ = browser_for_save_ ? save(path->string()) : load_file(path->string());
      if (message_.empty() && browser_for_save_) message_ = "saved " + path->string();
      browser_mine_ = false;
    }
  } else {
    browser_mine_ = false;
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##filter", "filter keys (e.g. tip, stage, humidity)", filter_, sizeof filter_);

  // The rows, by group.
  const std::string filter = filter_;
  ImGui::BeginChild("##param rows", {0, 0}, false);
  const char* group = nullptr;
  bool group_open = false;
  for (const auto& spec : physics::param_schema()) {
    if (!filter.empty() && std::string(spec.key).find(filter) == std::string::npos &&
        std::string(spec.group).find(filter) == std::string::npos)
      continue;
    if (!group || std::strcmp(group, spec.group) != 0) {
      if (group && group_open) ImGui::TreePop();
      group = spec.group;
      group_open = ImGui::TreeNodeEx(spec.group, ImGuiTreeNodeFlags_DefaultOpen * (!filter.empty() || std::strcmp(spec.group, "tip") == 0));
    }
    if (!group_open) continue;
    ImGui::PushID(spec.key);
    const bool overridden = std::any_of(overrides_.begin(), overrides_.end(), [&](const auto& r) { return r.key == spec.key; });
    ImGui::AlignTextToFramePadding();
    if (overridden) ImGui::TextColored({1.f, 0.78f, 0.35f, 1.f}, "%s", spec.key);
    else ImGui::TextUnformatted(spec.key);
    if (ImGui::IsItemHovered()) {
      std::string tip = spec.doc;
      if (spec.choices.empty())
        tip += "\nallowed: " + json::format_number(spec.min) + " .. " + (spec.max >= 1e299 ? "inf" : json::format_number(spec.max)) +
               " " + spec.unit;
      if (spec.need == physics::ParamNeed::defaulted && spec.choices.empty())
        tip += "\ndefault: " + json::format_number(spec.default_value);
      if (spec.need == physics::ParamNeed::derived) tip += std::string("\nderived: ") + spec.derived_doc;
      if (spec.need == physics::ParamNeed::required) tip += "\nrequired in a parameter file";
      ImGui::SetTooltip("%s", tip.c_str());
    }
    ImGui::SameLine(ImGui::GetContentRegionAvail().x * 0.52f);
    if (!spec.choices.empty()) {
      const std::size_t current = std::size_t(spec.get(params_));
      ImGui::SetNextItemWidth(-1);
      if (ImGui::BeginCombo("##v", spec.choices[current])) {
        for (std::size_t i = 0; i < spec.choices.size(); ++i)
          if (ImGui::Selectable(spec.choices[i], i == current)) {
            const std::string why = set_value(spec.key, spec.choices[i]);
            if (!why.empty()) errors_[spec.key] = why;
          }
        ImGui::EndCombo();
      }
    } else {
      auto it = editing_.find(spec.key);
      std::string text = it != editing_.end() ? it->second : value_text(spec);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s", text.c_str());
      ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 60);
      if (errors_.count(spec.key)) ImGui::PushStyleColor(ImGuiCol_FrameBg, IM_COL32(110, 30, 30, 255));
      const bool entered = ImGui::InputText("##v", buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue);
      if (errors_.count(spec.key)) ImGui::PopStyleColor();
      if (ImGui::IsItemActive()) editing_[spec.key] = buf;
      if (entered || ImGui::IsItemDeactivatedAfterEdit()) {
        const std::string why = set_value(spec.key, buf);
        if (why.empty()) errors_.erase(spec.key);
        else errors_[spec.key] = why;
        editing_.erase(spec.key);
      }
      ImGui::SameLine();
      const double v = spec.get(params_);
      ImGui::TextDisabled("%s", std::strcmp(spec.unit, "1") == 0 || !*spec.unit
                                    ? spec.unit
                                    : core::format_si(v, spec.unit, 3).c_str());
    }
    if (auto e = errors_.find(spec.key); e != errors_.end()) {
      ImGui::PushTextWrapPos(0);
      ImGui::TextColored({1.f, 0.45f, 0.4f, 1.f}, "refused: %s", e->second.c_str());
      ImGui::PopTextWrapPos();
    }
    ImGui::PopID();
  }
  if (group && group_open) ImGui::TreePop();
  ImGui::EndChild();
  return apply;
}

}  // namespace telenano::app::gui
