#include "haptics/slaves/daq.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/json.hpp"

namespace telenano::haptics {

const char* subdevice_kind_name(DaqSubdeviceKind kind) {
  switch (kind) {
    case DaqSubdeviceKind::analog_input: return "analog input";
    case DaqSubdeviceKind::analog_output: return "analog output";
    case DaqSubdeviceKind::other: break;
  }
  return "other";
}

const char* aref_name(DaqAref aref) {
  switch (aref) {
    case DaqAref::ground: return "ground";
    case DaqAref::common: return "common";
    case DaqAref::diff: return "diff";
    case DaqAref::other: break;
  }
  return "other";
}

ChannelCheck check_channel(const DaqBoardInfo& board, const DaqChannel& c, DaqSubdeviceKind expected) {
  using Part = ChannelCheck::Part;
  const std::string where = board.device + " (" + board.board + ")";
  if (c.subdevice < 0 || c.subdevice >= int(board.subdevices.size()))
    return {Part::subdevice, where + " has no subdevice " + std::to_string(c.subdevice) + " (it has 0.." +
                                 std::to_string(int(board.subdevices.size()) - 1) + ")"};
  const DaqSubdeviceInfo& s = board.subdevices[std::size_t(c.subdevice)];
  const std::string sub = "subdevice " + std::to_string(c.subdevice) + " of " + where;
  if (s.kind != expected)
    return {Part::subdevice, sub + " is " + subdevice_kind_name(s.kind) + ", not " + subdevice_kind_name(expected)};
  if (c.channel < 0 || c.channel >= s.channels)
    return {Part::channel, sub + " (" + subdevice_kind_name(s.kind) + ") has no channel " + std::to_string(c.channel) +
                               " (it has 0.." + std::to_string(s.channels - 1) + ")"};
  if (c.range < 0 || c.range >= int(s.ranges.size())) {
    std::string list;
    for (std::size_t i = 0; i < s.ranges.size(); ++i)
      list += (i ? ", " : "") + std::to_string(i) + ": [" + json::format_number(s.ranges[i].min_V) + ", " +
              json::format_number(s.ranges[i].max_V) + "] V";
    return {Part::range, sub + " has no range " + std::to_string(c.range) + " (its ranges: " + list + ")"};
  }
  return {};
}

const DaqRange& channel_range(const DaqBoardInfo& board, const DaqChannel& c) {
  return board.subdevices[std::size_t(c.subdevice)].ranges[std::size_t(c.range)];
}

double channel_resolution_V(const DaqBoardInfo& board, const DaqChannel& c) {
  const DaqRange& r = channel_range(board, c);
  return (r.max_V - r.min_V) / double(board.subdevices[std::size_t(c.subdevice)].maxdata);
}

std::uint32_t volts_to_code(double volts, const DaqRange& r, std::uint32_t maxdata) noexcept {
  if (!std::isfinite(volts)) volts = 0.5 * (r.min_V + r.max_V);
  const double x = std::round((volts - r.min_V) / (r.max_V - r.min_V) * double(maxdata));
  return static_cast<std::uint32_t>(std::clamp(x, 0.0, double(maxdata)));
}

double code_to_volts(std::uint32_t code, const DaqRange& r, std::uint32_t maxdata) noexcept {
  return r.min_V + (r.max_V - r.min_V) * double(code) / double(maxdata);
}

}  // namespace telenano::haptics
