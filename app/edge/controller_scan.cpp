#include "app/edge/controller_scan.hpp"

#include <cstdlib>

#include "haptics/nanonis/client.hpp"
#include "haptics/nanonis/scan.hpp"
#include "physics/core/error.hpp"

namespace telenano::edge {

bool is_controller_path(const std::string& path) { return path.rfind("nanonis://", 0) == 0; }

core::AfmFile grab_controller_scan(const std::string& path) {
  std::string rest = path.substr(10);
  int channel = -1;
  if (const auto slash = rest.find('/'); slash != std::string::npos) {
    const std::string c = rest.substr(slash + 1);
    char* end = nullptr;
    const long v = std::strtol(c.c_str(), &end, 10);
    if (c.empty() || *end || v < 0 || v > 127) throw FileError(path, "the channel '" + c + "' is not a signal index 0..127");
    channel = static_cast<int>(v);
    rest = rest.substr(0, slash);
  }
  const auto colon = rest.rfind(':');
  const int port = colon == std::string::npos ? 0 : std::atoi(rest.substr(colon + 1).c_str());
  if (colon == std::string::npos || port <= 0 || port > 65535) throw FileError(path, "expected nanonis://HOST:PORT[/CHANNEL]");
  nanonis::ScanFrame s;
  try {
    s = nanonis::grab_scan(rest.substr(0, colon), port, channel);
  } catch (const std::runtime_error& e) {
    throw FileError(path, e.what());
  }
  core::HeightMap m(s.columns, s.rows, s.width_m, s.height_m);
  m.xoff_m = s.center_x_m - 0.5 * s.width_m;
  m.yoff_m = s.center_y_m - 0.5 * s.height_m;
  m.z_unit = "m";
  m.title = s.channel_name;
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = s.data[i];
  m.metadata["source"] = path;
  m.metadata["scan angle deg"] = std::to_string(s.angle_deg);
  m.metadata["channel index"] = std::to_string(s.channel_index);
  core::AfmFile f;
  f.path = path;
  f.format = "nanonis-scan";
  f.channels.push_back(std::move(m));
  return f;
}

}  // namespace telenano::edge
