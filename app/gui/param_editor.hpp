// The parameter editor, generated from the schema (physics/params/params_schema.cpp):
// one row per key, grouped as the schema groups them, with the unit, the
// bounds and the doc line; a value is only taken when the whole set still
// validates, otherwise the row shows the loader's reason and keeps the old
// value. Presets (assets/params/*.json), load and save through the browser.
// Edits are overrides on top of the loaded file, so the saved file is the
// complete resolved set (params_to_json).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "app/gui/file_browser.hpp"
#include "physics/core/json.hpp"
#include "physics/params/params.hpp"

namespace telenano::app::gui {

class ParamEditor {
 public:
  // `presets_dir` holds the *.json presets.
  explicit ParamEditor(std::string presets_dir);

  // Replace the set. Return "" or the reason it was refused (then nothing changes).
  std::string load_preset(const std::string& name);
  // `overrides` start as edits on top of the file (a scenario's own changes).
  std::string load_file(const std::string& path, const physics::ParamOverrides& overrides = {});
  // One value as text (as the editor's field gives it): "" when accepted,
  // else the reason (the loader's message: key, value, allowed range).
  std::string set_value(const std::string& key, const std::string& text);
  // set_value, and a refusal is shown on the key's row as the field does.
  std::string edit(const std::string& key, const std::string& text) {
    std::string why = set_value(key, text);
    if (why.empty()) errors_.erase(key);
    else errors_[key] = why;
    return why;
  }
  // Write the resolved set; "" or the reason.
  std::string save(const std::string& path) const;

  const physics::Params& params() const { return params_; }
  const std::string& source_name() const { return source_name_; }
  std::vector<std::string> preset_names() const;
  // Keys changed from the loaded file, as "key=value" overrides.
  const physics::ParamOverrides& overrides() const { return overrides_; }
  // True after a change until the owner calls mark_applied().
  bool dirty() const { return dirty_; }
  void mark_applied() { dirty_ = false; }

  // Draw the editor into the current window. True when "Apply" was pressed.
  bool draw(FileBrowser& browser);

 private:
  std::string reload(const json::Value& doc, const std::string& origin, physics::ParamOverrides overrides);
  std::string value_text(const physics::ParamSpec& spec) const;

  std::string presets_dir_;
  json::Value base_doc_;
  std::string origin_, source_name_;
  physics::Params params_;
  physics::ParamOverrides overrides_;
  std::map<std::string, std::string> editing_;  // key -> text being typed
  std::map<std::string, std::string> errors_;   // key -> why the last value was refused
  std::string message_;
  bool dirty_ = false;
  bool browser_for_save_ = false, browser_mine_ = false;
  char filter_[64] = {};
};

}  // namespace telenano::app::gui
