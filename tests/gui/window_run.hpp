// What the window tests share (tests/gui/test_gui_*.cpp): the app runs
// under Xvfb at 1600x1000 (skipped without xvfb-run), and each screenshot
// has its JSON beside it (widgets, readouts, summary).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "physics/core/json.hpp"

namespace telenano::test_gui {

inline const char* kXvfb = "xvfb-run -a -s '-screen 0 1600x1000x24'";

inline bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

inline json::Value read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str(), p.string());
}

}  // namespace telenano::test_gui
