// Reading the Comedi master's parameter file, and finding /dev/comedi*
// (compiled with or without comedilib).
#include <filesystem>

#include "haptics/devices/comedi_device.hpp"
#include "haptics/devices/param_fields.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {

// `gain` names the channel's conversion (m_per_V, N_per_V, V_per_N) and its unit.
ComediChannelConfig channel_from_json(const json::Value& object, const std::string& source, ComediChannelConfig c,
                                      const physics::NumberField& gain) {
  FieldReader r(object, source);
  r.integer("subdevice", c.subdevice, 0, 255)
      .integer("channel", c.channel, 0, 4095)
      .integer("range", c.range, 0, 255)
      .text("aref", c.aref)
      .number(gain, c.si_per_V)
      .number({"offset", "SI (A/D) or V (D/A)", -1e9, 1e9, "added after the gain"}, c.offset);
  r.finish();
  if (c.aref != "ground" && c.aref != "common" && c.aref != "diff" && c.aref != "other")
    throw InputError(source + ": 'aref' = '" + c.aref + "' (expected ground, common, diff or other)");
  if (c.si_per_V == 0) throw InputError(source + ": '" + gain.key + "' must not be 0");
  return c;
}

}  // namespace

ComediMasterConfig comedi_config_from_json(const json::Value& object, const std::string& source) {
  ComediMasterConfig c;
  FieldReader r(object, source);
  r.text("device", c.device).text("calibration", c.calibration);
  if (const json::Value* v = r.object("position"))
    c.position = channel_from_json(*v, source + ": position", c.position,
                                   {"m_per_V", "m/V", -1e9, 1e9, "the position sensor's metres per volt"});
  if (const json::Value* v = r.object("force"))
    c.force = channel_from_json(*v, source + ": force", c.force, {"N_per_V", "N/V", -1e9, 1e9, "the force sensor's newtons per volt"});
  if (const json::Value* v = r.object("motor"))
    c.motor = channel_from_json(*v, source + ": motor", c.motor, {"V_per_N", "V/N", -1e9, 1e9, "the motor drive's volts per newton"});
  if (const json::Value* v = r.object("arm")) c.arm = linear_motor_params_from_json(*v, source + ": arm");
  r.finish();
  return c;
}

ComediMasterConfig read_comedi_config(const std::string& path) {
  return comedi_config_from_json(json::parse_file(path), path);
}

std::vector<std::string> comedi_device_nodes() {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("comedi", 0) == 0 && name.find('_') == std::string::npos) nodes.push_back(entry.path().string());
  }
  return nodes;
}

}  // namespace telenano::haptics
