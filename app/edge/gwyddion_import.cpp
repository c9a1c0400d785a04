#include "app/edge/gwyddion_import.hpp"

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "app/edge/subprocess.hpp"
#include "physics/core/error.hpp"
#include "physics/core/json.hpp"
#include "physics/io/gwy.hpp"

namespace telenano::edge {

namespace {

// A fresh folder under the temp dir, removed with its contents on scope exit.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "telenano-gwy-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw FileError(tmpl, "cannot create a temporary folder");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const char* name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string require_gwyddion(const std::string& path) {
  const std::string program = gwyddion_program();
  if (program.empty())
    throw FileError(path, "is not a format telenano reads itself, and Gwyddion, which imports vendor formats, is " +
                              gwyddion_install_hint());
  return program;
}

std::string describe_failure(const ProcessResult& r, const std::string& log, double timeout_s) {
  if (!r.started) return "cannot run Gwyddion: " + r.error;
  if (r.timed_out) return "Gwyddion did not finish within " + json::format_number(timeout_s) + " s";
  if (r.signal) return "Gwyddion was killed by signal " + std::to_string(r.signal);
  const std::string said = last_line_of(log);
  return "Gwyddion failed (exit " + std::to_string(r.exit_code) + ")" + (said.empty() ? "" : ": " + said);
}

}  // namespace

std::string gwyddion_program() {
  if (const char* env = std::getenv("TELENANO_GWYDDION"); env && *env) return find_program(env);
  return find_program("gwyddion");
}

std::string gwyddion_install_hint() {
  return "not installed (Debian/Ubuntu: sudo apt-get install gwyddion; or set TELENANO_GWYDDION to its path)";
}

std::optional<std::string> gwyddion_identify(const std::string& path, double timeout_s) {
  const std::string program = require_gwyddion(path);
  TempDir tmp;
  const std::string log = tmp.file("identify.log");
  const ProcessResult r = run_process({program, "--identify", path}, timeout_s, log);
  // "FILE: Description (.ext) [module, score]" or "FILE: Unknown" (exit 1).
  const std::string line = last_line_of(log);
  if (r.started && !r.timed_out && r.signal == 0) {
    const std::size_t open = line.rfind('[');
    const std::size_t comma = line.find(',', open == std::string::npos ? 0 : open);
    if (open != std::string::npos && comma != std::string::npos && line.back() == ']')
      return line.substr(open + 1, comma - open - 1);
    if (r.exit_code != 0 || line.ends_with(": Unknown")) return std::nullopt;
  }
  throw FileError(path, describe_failure(r, log, timeout_s));
}

core::AfmFile import_with_gwyddion(const std::string& path, double timeout_s) {
  const std::string program = require_gwyddion(path);
  if (!std::filesystem::is_regular_file(path)) throw FileError(path, "cannot open: no such file");
  const auto module = gwyddion_identify(path, timeout_s);
  if (!module) throw FileError(path, "neither telenano nor Gwyddion recognises this file format");
  TempDir tmp;
  const std::string out = tmp.file("import.gwy");
  const std::string log = tmp.file("convert.log");
  const ProcessResult r = run_process({program, "--convert-to-gwy=" + out, path}, timeout_s, log);
  if (!r.ok() || !std::filesystem::exists(out)) throw FileError(path, describe_failure(r, log, timeout_s));
  core::AfmFile file;
  try {
    file = io::read_gwy(out);
  } catch (const FileError& e) {
    // The converted file is ours and temporary: name the input instead.
    std::string reason = e.what();
    if (reason.starts_with(e.path() + ": ")) reason.erase(0, e.path().size() + 2);
    if (reason.find("no image channel") != std::string::npos)
      throw FileError(path, "Gwyddion reads it (" + *module + ") but it holds no image channel");
    throw FileError(path, "Gwyddion's conversion of it is unreadable: " + reason);
  }
  file.path = path;
  file.format = *module;
  return file;
}

}  // namespace telenano::edge
