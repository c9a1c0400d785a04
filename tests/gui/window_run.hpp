// What the window tests share (tests/gui/test_gui_*.cpp): the app runs
// under Xvfb at 1600x1000 (skipped without xvfb-run), and each screenshot
// has its JSON beside it (widgets, readouts, summary).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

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

// A readout of a screenshot's JSON ("values"): a number (a bool as 0 or 1;
// std::runtime_error when it is missing) or a text ("" when missing).
inline double readout_number(const json::Value& doc, const std::string& name) {
  const json::Value* v = doc.find("values")->find(name);
  if (!v) throw std::runtime_error("no value " + name + " in the screenshot JSON");
  return v->is_bool() ? double(v->as_bool()) : v->as_number();
}
inline std::string readout_text(const json::Value& doc, const std::string& name) {
  const json::Value* v = doc.find("values")->find(name);
  return v && v->is_string() ? v->as_string() : "";
}

// A rig file for `telenano rig-sim` in `dir` (lab.json): the shipped
// nanonis.json with `values` on top. The link gets 1 s to reply and 5 Hz
// at least (the shipped 0.1 s and 50 Hz are faults on this shared machine
// while llvmpipe draws the window; the window tests are about the window).
inline std::string rig_sim_rig_file(const std::filesystem::path& dir, const json::Value& values = json::Value()) {
  json::Value rig = read_json(std::filesystem::path(TELENANO_SOURCE_DIR) / "assets/rigs/nanonis.json");
  rig["values"]["reply_timeout_s"] = 1.0;
  rig["values"]["min_io_rate_hz"] = 5.0;
  if (values.is_object())
    for (const auto& [k, v] : values.as_object()) rig["values"][k] = v;
  const std::filesystem::path path = dir / "lab.json";
  std::ofstream(path) << rig.dump_pretty();
  return path.string();
}

// The port of a rig-sim's listening line (0: none within 10 s).
template <class Server>
int rig_sim_port(Server& server) {
  if (!server.started()) return 0;
  const std::string line = server.line(10);
  return line.empty() ? 0 : int(json::parse(line).find("nanonis_port")->as_number());
}

}  // namespace telenano::test_gui
