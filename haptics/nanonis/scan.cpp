#include "haptics/nanonis/scan.hpp"

#include <algorithm>

#include "haptics/nanonis/client.hpp"
#include "haptics/nanonis/functions.hpp"

namespace telenano::nanonis {

ScanFrame grab_scan(const std::string& host, int port, int channel, bool forward, double timeout_s) {
  Client c(host, port, timeout_s);
  const auto frame = c.call<fn::ScanFrameGet>({});
  const auto buffer = c.call<fn::ScanBufferGet>({});
  if (buffer.channels.empty()) throw ProtocolError("Scan.BufferGet: no channel is recorded");
  const std::int32_t index = channel >= 0 ? channel : buffer.channels[0];
  if (std::find(buffer.channels.begin(), buffer.channels.end(), index) == buffer.channels.end())
    throw ProtocolError("Scan.BufferGet: channel " + std::to_string(index) + " is not recorded");
  const auto grab = c.call<fn::ScanFrameDataGrab>({static_cast<std::uint32_t>(index), forward ? 1u : 0u});
  if (grab.rows <= 0 || grab.columns <= 0) throw ProtocolError("Scan.FrameDataGrab: an empty frame");
  ScanFrame s;
  s.center_x_m = frame.center_x_m, s.center_y_m = frame.center_y_m;
  s.width_m = frame.width_m, s.height_m = frame.height_m, s.angle_deg = frame.angle_deg;
  s.channel_name = grab.channel_name;
  s.channel_index = index;
  s.rows = grab.rows, s.columns = grab.columns;
  s.data = grab.data;
  // A frame scanned upward arrives bottom line first.
  if (grab.direction_up)
    for (int r = 0; r < s.rows / 2; ++r)
      std::swap_ranges(s.data.begin() + std::ptrdiff_t(r) * s.columns, s.data.begin() + std::ptrdiff_t(r + 1) * s.columns,
                       s.data.begin() + std::ptrdiff_t(s.rows - 1 - r) * s.columns);
  return s;
}

}  // namespace telenano::nanonis
