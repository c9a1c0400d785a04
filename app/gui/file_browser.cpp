#include "app/gui/file_browser.hpp"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cstring>

namespace telenano::app::gui {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string human_size(std::uintmax_t bytes) {
  char buf[32];
  if (bytes < 1024) std::snprintf(buf, sizeof buf, "%ju B", bytes);
  else if (bytes < 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f kB", double(bytes) / 1024);
  else std::snprintf(buf, sizeof buf, "%.1f MB", double(bytes) / (1024 * 1024));
  return buf;
}

}  // namespace

std::vector<DirEntry> list_directory(const fs::path& dir, const std::vector<std::string>& extensions, bool show_hidden,
                                     std::string& error) {
  error.clear();
  std::vector<DirEntry> out;
  std::error_code ec;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    error = dir.string() + ": " + ec.message();
    return out;
  }
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) {
      error = dir.string() + ": " + ec.message();
      break;
    }
    const std::string name = it->path().filename().string();
    if (!show_hidden && !name.empty() && name[0] == '.') continue;
    std::error_code type_ec;
    DirEntry e;
    e.name = name;
    e.is_dir = it->is_directory(type_ec);
    if (!e.is_dir) {
      if (!extensions.empty() &&
          std::find(extensions.begin(), extensions.end(), lower(it->path().extension().string())) == extensions.end())
        continue;
      e.size = it->file_size(type_ec);
      if (type_ec) e.size = 0;
    }
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const DirEntry& a, const DirEntry& b) {
    if (a.is_dir != b.is_dir) return a.is_dir;
    const std::string la = lower(a.name), lb = lower(b.name);
    return la != lb ? la < lb : a.name < b.name;
  });
  return out;
}

void FileBrowser::open(Mode mode, std::string title, const fs::path& start_dir, std::vector<std::string> extensions,
                       std::string name) {
  mode_ = mode;
  title_ = std::move(title);
  extensions_.clear();
  for (auto& e : extensions) extensions_.push_back(lower(e));
  file_name = std::move(name);
  open_ = true;
  center_ = true;
  std::error_code ec;
  fs::path dir = fs::absolute(start_dir.empty() ? fs::path(".") : start_dir, ec);
  if (!fs::is_directory(dir, ec)) dir = fs::current_path(ec);
  set_directory(dir);
}

void FileBrowser::set_directory(const fs::path& dir) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(dir, ec);
  dir_ = ec ? dir : canonical;
  std::snprintf(dir_text_, sizeof dir_text_, "%s", dir_.string().c_str());
  refresh();
}

void FileBrowser::refresh() {
  static const std::vector<std::string> none;
  entries_ = list_directory(dir_, all_files_ ? none : extensions_, show_hidden_, error_);
}

std::optional<fs::path> FileBrowser::draw() {
  if (!open_) return std::nullopt;
  std::optional<fs::path> chosen;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  if (center_) {
    ImGui::SetNextWindowPos({vp->WorkPos.x + vp->WorkSize.x / 2, vp->WorkPos.y + vp->WorkSize.y / 2}, ImGuiCond_Always,
                            {0.5f, 0.5f});
    ImGui::SetNextWindowSize({std::min(720.f, vp->WorkSize.x - 40), std::min(520.f, vp->WorkSize.y - 40)},
                             ImGuiCond_Always);
    ImGui::SetNextWindowFocus();
    center_ = false;
  }
  bool keep = true;
  if (!ImGui::Begin((title_ + "###file browser").c_str(), &keep, ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    open_ = keep;
    return std::nullopt;
  }
  // Folder line: up, the path (editable), refresh.
  if (ImGui::Button("Up") && dir_.has_parent_path()) set_directory(dir_.parent_path());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-150);
  if (ImGui::InputText("##dir", dir_text_, sizeof dir_text_, ImGuiInputTextFlags_EnterReturnsTrue))
    set_directory(fs::path(dir_text_));
  ImGui::SameLine();
  if (ImGui::Checkbox("all files", &all_files_)) refresh();
  if (!error_.empty()) ImGui::TextColored({1.f, 0.45f, 0.4f, 1.f}, "%s", error_.c_str());

  // The list.
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2 + 6;
  if (ImGui::BeginChild("##entries", {0, -footer}, true)) {
    for (const DirEntry& e : entries_) {
      const std::string label = e.is_dir ? "[dir] " + e.name + "/" : e.name;
      const bool selected = !e.is_dir && e.name == file_name;
      if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (e.is_dir) {
          if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
            set_directory(dir_ / e.name);
            break;
          }
        } else {
          file_name = e.name;
          if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) chosen = dir_ / e.name;
        }
      }
      if (!e.is_dir) {
        ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 80);
        ImGui::TextDisabled("%s", human_size(e.size).c_str());
      }
    }
  }
  ImGui::EndChild();

  // Name and the action.
  char name[512];
  std::snprintf(name, sizeof name, "%s", file_name.c_str());
  ImGui::SetNextItemWidth(-200);
  if (ImGui::InputText("##name", name, sizeof name)) file_name = name;
  ImGui::SameLine();
  const bool can = !file_name.empty();
  if (!can) ImGui::BeginDisabled();
  if (ImGui::Button(mode_ == Mode::open ? "Open" : "Save", {90, 0})) chosen = dir_ / file_name;
  if (!can) ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Cancel", {90, 0})) keep = false;
  if (!extensions_.empty()) {
    std::string filter = "shows:";
    for (const auto& e : extensions_) filter += " " + e;
    ImGui::TextDisabled("%s", filter.c_str());
  }
  ImGui::End();

  if (chosen && mode_ == Mode::open) {
    std::error_code ec;
    if (!fs::is_regular_file(*chosen, ec)) {
      error_ = chosen->string() + " is not a file";
      chosen.reset();
    }
  }
  open_ = keep && !chosen;
  return chosen;
}

}  // namespace telenano::app::gui
