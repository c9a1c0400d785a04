// A small file browser over std::filesystem (no dialog library is packaged
// for Debian): a window listing one folder, folders first, files filtered
// by extension; double-click enters a folder or picks a file. Open and save.
//
//   browser.open(FileBrowser::Mode::open, "Open AFM file", ".", {".gwy", ".gsf"});
//   if (auto path = browser.draw()) load(*path);   // every frame
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace telenano::app::gui {

struct DirEntry {
  std::string name;
  bool is_dir = false;
  std::uintmax_t size = 0;
};

// The entries of `dir`, folders first, each group sorted by name (case
// folded); files only when their extension (lower case, with the dot) is in
// `extensions` (empty: all). Hidden entries (".x") only when asked. An
// unreadable folder gives an empty list and `error`.
std::vector<DirEntry> list_directory(const std::filesystem::path& dir, const std::vector<std::string>& extensions,
                                     bool show_hidden, std::string& error);

class FileBrowser {
 public:
  enum class Mode { open, save };

  void open(Mode mode, std::string title, const std::filesystem::path& start_dir, std::vector<std::string> extensions,
            std::string file_name = "");
  void close() { open_ = false; }
  bool is_open() const { return open_; }
  Mode mode() const { return mode_; }

  // Draws the window while open; returns the chosen path once (and closes).
  std::optional<std::filesystem::path> draw();

  // Navigation (also what the window's buttons do).
  void set_directory(const std::filesystem::path& dir);
  const std::filesystem::path& directory() const { return dir_; }
  const std::vector<DirEntry>& entries() const { return entries_; }
  const std::string& error() const { return error_; }
  std::string file_name;  // the selected or typed name

 private:
  void refresh();
  bool open_ = false;
  Mode mode_ = Mode::open;
  std::string title_;
  std::filesystem::path dir_;
  std::vector<std::string> extensions_;
  std::vector<DirEntry> entries_;
  std::string error_;
  bool all_files_ = false, show_hidden_ = false, center_ = false;
  char dir_text_[1024] = {};
};

}  // namespace telenano::app::gui
