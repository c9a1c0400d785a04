#include "app/edge/gwyddion_import.hpp"

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "physics/core/cleanup_on_signal.hpp"
#include "app/edge/subprocess.hpp"
#include "app/edge/wsxm_header.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/json.hpp"
#include "physics/io/gwy.hpp"

namespace telenano::edge {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTempPrefix = "telenano-gwy-";

// Folders "telenano-gwy-<pid>-XXXXXX" whose process is gone (it was killed
// by SIGKILL mid-import, when no handler runs): removed before a new import.
void remove_stale_temp_dirs(const fs::path& tmp) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(tmp, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kTempPrefix, 0) != 0) continue;
    const std::size_t dash = name.find('-', std::strlen(kTempPrefix));
    if (dash == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + std::strlen(kTempPrefix), nullptr, 10);
    struct stat st {};
    if (pid <= 0 || ::lstat(entry.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid()) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // still running (or not ours to ask)
    std::error_code rm;
    fs::remove_all(entry.path(), rm);
  }
}

// A fresh folder under the temp dir, removed with its contents on scope
// exit, and by the signal handler if telenano is stopped meanwhile.
class TempDir {
 public:
  TempDir() {
    std::error_code ec;
    const fs::path tmp = fs::temp_directory_path(ec);
    if (ec) throw FileError("$TMPDIR", "no usable temporary folder: " + ec.message());
    remove_stale_temp_dirs(tmp);
    std::string tmpl = (tmp / (kTempPrefix + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (!mkdtemp(tmpl.data()))
      throw FileError(tmpl, std::string("cannot create a temporary folder: ") + std::strerror(errno));
    path_ = tmpl;
    guard_ = std::make_unique<core::ScopedRemoval>(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string file(const char* name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
  std::unique_ptr<core::ScopedRemoval> guard_;
};

// A file of the temporary folder, registered for the signal handler.
struct TempFile {
  std::string path;
  core::ScopedRemoval guard;
  TempFile(const TempDir& dir, const char* name) : path(dir.file(name)), guard(path) {}
};

std::string require_gwyddion(const std::string& path) {
  const std::string program = gwyddion_program();
  if (program.empty())
    throw FileError(path, "is not a format telenano reads itself, and Gwyddion, which imports vendor formats, is " +
                              gwyddion_install_hint());
  return program;
}

// What Gwyddion said about the input: its message lines start with the
// input's path. Lines naming our temporary folder ("Cannot write
// /tmp/telenano-gwy-.../import.gwy: No data.") are its consequence, not
// the reason, and name a file that is gone by the time the user reads it.
std::string gwyddion_reason(const std::string& log, const std::string& input, const fs::path& temp_dir) {
  const std::vector<std::string> lines = lines_of(log);
  const std::string prefix = input + ": ";
  std::string allocation;
  for (const auto& line : lines) {
    if (line.rfind(prefix, 0) == 0 && line.size() > prefix.size()) return line.substr(prefix.size(), 300);
    if (line.find("failed to allocate") != std::string::npos) allocation = line;
  }
  if (!allocation.empty()) {
    const std::size_t at = allocation.find("failed to allocate");
    return "it ran out of memory: " + allocation.substr(at, 80);
  }
  std::string last;
  for (const auto& line : lines)
    if (!line.empty() && line.find(temp_dir.string()) == std::string::npos) last = line.substr(0, 300);
  return last;
}

std::string describe_failure(const ProcessResult& r, const std::string& log, const std::string& input,
                             const fs::path& temp_dir, double timeout_s, const ProcessLimits& limits,
                             const std::string& output = "") {
  if (!r.started) return "cannot run Gwyddion: " + r.error;
  if (r.timed_out) return "Gwyddion did not finish within " + json::format_number(timeout_s) + " s";
  const std::string said = gwyddion_reason(log, input, temp_dir);
  std::error_code ec;
  const bool output_full =
      !output.empty() && limits.file_bytes > 0 && fs::exists(output, ec) && fs::file_size(output, ec) >= limits.file_bytes;
  if (r.signal == SIGXFSZ || output_full)
    return "Gwyddion's conversion grew past the " + core::byte_size_text(limits.file_bytes) +
           " a file of this size can need (a damaged header claiming more data than there is?)";
  if (r.signal == SIGXCPU || (r.signal == SIGKILL && limits.cpu_s > 0))
    return "Gwyddion used more than its " + json::format_number(limits.cpu_s) + " s of CPU time";
  if (r.signal)
    return "Gwyddion was killed by signal " + std::to_string(r.signal) + (said.empty() ? "" : " (" + said + ")");
  return "Gwyddion failed (exit " + std::to_string(r.exit_code) + ")" + (said.empty() ? "" : ": " + said);
}

// The fences around one conversion, from the input's size: memory for the
// program and the data it makes of the file, and room for its output.
ProcessLimits import_limits(std::uint64_t input_bytes, double timeout_s) {
  ProcessLimits l;
  l.cpu_s = timeout_s;
  l.address_space_bytes = std::min<std::uint64_t>((std::uint64_t(512) << 20) + 32 * input_bytes, std::uint64_t(16) << 30);
  l.file_bytes = std::min<std::uint64_t>((std::uint64_t(64) << 20) + 64 * input_bytes, std::uint64_t(8) << 30);
  return l;
}

// What a real scan can be: an SPM image is at most centimetres wide, and
// every sample took at least a byte of the file unless it was compressed
// (32:1 is more than any AFM data compresses). A conversion beyond either
// came from a damaged header, read by a generic module.
constexpr double kMaxScanSide_m = 0.1;
constexpr std::uint64_t kMaxSamplesPerInputByte = 32;

void check_plausible(const core::AfmFile& file, const std::string& path, std::uint64_t input_bytes,
                     const std::string& module) {
  std::uint64_t samples = 0;
  for (const auto& map : file.channels) {
    samples += map.data.size();
    if (!(std::abs(map.xreal_m) <= kMaxScanSide_m && std::abs(map.yreal_m) <= kMaxScanSide_m))
      throw FileError(path, "Gwyddion's " + module + " module makes a " + std::to_string(map.xres) + "x" +
                                std::to_string(map.yres) + " image " + json::format_number(map.xreal_m) + " m x " +
                                json::format_number(map.yreal_m) + " m of it, larger than any scan (" +
                                json::format_number(kMaxScanSide_m) + " m): the file is damaged or not what it seems");
  }
  if (samples > kMaxSamplesPerInputByte * input_bytes + 65536)
    throw FileError(path, "Gwyddion's " + module + " module makes " + std::to_string(samples) + " samples of a " +
                              std::to_string(input_bytes) + "-byte file, more than it can hold: the file is damaged");
}

}  // namespace

std::string gwyddion_program() {
  if (const char* env = std::getenv("TELENANO_GWYDDION"); env && *env) return find_program(env);
  return find_program("gwyddion");
}

std::string gwyddion_install_hint() {
  return "not installed (Debian/Ubuntu: sudo apt-get install gwyddion; or set TELENANO_GWYDDION to its path)";
}

bool is_generic_image_module(const std::string& module) { return module == "tiff" || module == "pixmap"; }

std::optional<std::string> gwyddion_identify(const std::string& path, double timeout_s) {
  const std::string program = require_gwyddion(path);
  TempDir tmp;
  const TempFile log(tmp, "identify.log");
  ProcessLimits limits;
  limits.cpu_s = timeout_s;
  limits.address_space_bytes = std::uint64_t(1) << 30;  // --identify reads a header, not the data
  limits.file_bytes = std::uint64_t(1) << 20;
  const ProcessResult r = run_process({program, "--identify", path}, timeout_s, log.path, limits);
  // "FILE: Description (.ext) [module, score]" or "FILE: Unknown" (exit 1).
  const std::string line = last_line_of(log.path);
  if (r.started && !r.timed_out && r.signal == 0) {
    const std::size_t open = line.rfind('[');
    const std::size_t comma = line.find(',', open == std::string::npos ? 0 : open);
    if (open != std::string::npos && comma != std::string::npos && line.back() == ']')
      return line.substr(open + 1, comma - open - 1);
    if (r.exit_code != 0 || line.ends_with(": Unknown")) return std::nullopt;
  }
  throw FileError(path, describe_failure(r, log.path, path, tmp.path(), timeout_s, limits));
}

core::AfmFile import_with_gwyddion(const std::string& path, double timeout_s) {
  const std::string program = require_gwyddion(path);
  // A regular file (not a folder, FIFO or device), and its size for the limits.
  core::read_file_head(path, 0);
  std::error_code size_ec;
  const std::uint64_t input_bytes = fs::file_size(path, size_ec);
  const auto module = gwyddion_identify(path, timeout_s);
  if (!module) throw FileError(path, "neither telenano nor Gwyddion recognises this file format");
  TempDir tmp;
  const TempFile out(tmp, "import.gwy");
  const TempFile log(tmp, "convert.log");
  const ProcessLimits limits = import_limits(input_bytes, timeout_s);
  const ProcessResult r = run_process({program, "--convert-to-gwy=" + out.path, path}, timeout_s, log.path, limits);
  std::error_code ec;
  if (!r.ok() || !fs::exists(out.path, ec))
    throw FileError(path, describe_failure(r, log.path, path, tmp.path(), timeout_s, limits, out.path));
  core::AfmFile file;
  try {
    file = io::read_gwy(out.path);
  } catch (const FileError& e) {
    // The converted file is ours and temporary: name the input instead.
    std::string reason = e.what();
    if (reason.starts_with(e.path() + ": ")) reason.erase(0, e.path().size() + 2);
    if (reason.find("no image channel") != std::string::npos)
      throw FileError(path, "Gwyddion reads it (" + *module + ") but it holds no image channel");
    throw FileError(path, "Gwyddion's conversion of it is unreadable: " + reason);
  }
  check_plausible(file, path, input_bytes, *module);
  file.path = path;
  file.format = *module;
  if (*module == "wsxmfile") correct_wsxm_latin1_micro(file, path);
  return file;
}

}  // namespace telenano::edge
