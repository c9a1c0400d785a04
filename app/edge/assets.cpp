#include "app/edge/assets.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::edge {

namespace {
std::string from_env_or(const char* var, const char* fallback) {
  const char* v = std::getenv(var);
  return (v && *v) ? std::string(v) : std::string(fallback);
}
}  // namespace

std::string assets_dir() { return from_env_or("TELENANO_ASSETS_DIR", TELENANO_ASSETS_DIR_DEFAULT); }
std::string shaders_dir() { return from_env_or("TELENANO_SHADERS_DIR", TELENANO_SHADERS_DIR_DEFAULT); }

std::string preset_path(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(assets_dir()) / "params";
  const fs::path p = dir / (name + ".json");
  if (fs::is_regular_file(p)) return p.string();
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown preset '" + name + "' (in " + dir.string() + ": " + (list.empty() ? "none" : list) + ")");
}

}  // namespace telenano::edge
