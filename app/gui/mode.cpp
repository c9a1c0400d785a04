#include "app/gui/mode.hpp"

#include <array>

namespace telenano::app::gui {

namespace {

// One row a mode: its name, another name it answers to, its top-bar label
// (nullptr: not picked from the top bar). In the top bar's order.
struct ModeRow {
  ModeKind kind;
  const char* name;
  const char* alias;
  const char* button;
};
constexpr std::array<ModeRow, 8> kModeTable = {{
    {ModeKind::touch, "tele-touch", "touch", "Tele-touch"},
    {ModeKind::tactile, "tactile", "tactile", "Surface tactile"},
    {ModeKind::viewer, "viewer", "file-viewer", "File viewer"},
    {ModeKind::push, "push", "pushing", "Pushing"},
    {ModeKind::push3d, "push-3d", "push3d", "3-DOF push"},
    {ModeKind::train, "training", "train", "Training"},
    {ModeKind::calibrate, "calibration", "calibrate", "Calibration"},
    {ModeKind::replay, "replay", "replay", nullptr},
}};

const ModeRow& row(ModeKind kind) {
  for (const ModeRow& r : kModeTable)
    if (r.kind == kind) return r;
  return kModeTable.front();
}

}  // namespace

const char* mode_name(ModeKind kind) { return row(kind).name; }

const char* mode_button(ModeKind kind) { return row(kind).button; }

std::optional<ModeKind> parse_mode(const std::string& name) {
  for (const ModeRow& r : kModeTable)
    if (r.button && (name == r.name || name == r.alias)) return r.kind;
  return std::nullopt;
}

std::vector<std::string> mode_words() {
  std::vector<std::string> words;
  for (const ModeRow& r : kModeTable)
    if (r.button) {
      words.emplace_back(r.name);
      if (std::string(r.alias) != r.name) words.emplace_back(r.alias);
    }
  return words;
}

const std::vector<ModeKind>& selectable_modes() {
  static const std::vector<ModeKind> modes = [] {
    std::vector<ModeKind> m;
    for (const ModeRow& r : kModeTable)
      if (r.button) m.push_back(r.kind);
    return m;
  }();
  return modes;
}

}  // namespace telenano::app::gui
