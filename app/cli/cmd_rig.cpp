// `telenano rig check --slave comedi:RIG.json|comedi:sim|nanonis://HOST:PORT`:
// what the rig is (docs/rig.md): the rig file checked against the board or
// the controller, every channel with its range and resolution, a reading of
// every input, the bridge constants, the cantilever and the calibration
// applied. One JSON object; nothing is written to the hardware.
#include <cmath>
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/edge/assets.hpp"
#include "haptics/nanonis/client.hpp"
#include "haptics/nanonis/functions.hpp"
#include "haptics/slaves/comedi_daq.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/error.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

namespace {

using haptics::DaqChannel;
using haptics::RigConfig;

json::Value channel_json(const haptics::DaqBoardInfo& board, const DaqChannel& c, double m_per_V) {
  const haptics::DaqRange& r = haptics::channel_range(board, c);
  json::Value v;
  v["subdevice"] = c.subdevice;
  v["channel"] = c.channel;
  v["range"] = c.range;
  v["range_V"] = json::Array{r.min_V, r.max_V};
  v["resolution_V"] = haptics::channel_resolution_V(board, c);
  if (m_per_V != 0) {
    v["m_per_V"] = m_per_V;
    v["resolution_m"] = std::abs(m_per_V) * haptics::channel_resolution_V(board, c);
  }
  return v;
}

json::Value common_json(const RigConfig& rig) {
  json::Value out;
  out["rig"] = rig.name;
  out["file"] = rig.origin;
  json::Value b;
  b["G1"] = rig.bridge.gain_1;
  b["G2"] = rig.bridge.gain_2;
  b["V_off_V"] = rig.bridge.offset_V;
  b["S_m_per_V"] = rig.bridge.sensitivity_m_per_V;
  b["amplifier_limit_V"] = rig.bridge.amplifier_limit_V;
  out["bridge"] = b;
  json::Value c;
  c["name"] = rig.cantilever_name;
  c["k_c_N_per_m"] = rig.k_c_N_per_m;
  out["cantilever"] = c;
  json::Value cal;
  cal["file"] = rig.calibration_file.empty() ? json::Value(nullptr) : json::Value(rig.calibration_file);
  cal["date"] = rig.calibration_date.empty() ? json::Value(nullptr) : json::Value(rig.calibration_date);
  out["calibration"] = cal;
  json::Value l;
  l["z_slew_limit_m_per_s"] = rig.limits.z_slew_m_per_s;
  l["xy_slew_limit_m_per_s"] = rig.limits.xy_slew_m_per_s;
  l["soft_limit_beyond_contact_m"] = rig.limits.beyond_contact_m;
  l["retreat_distance_m"] = rig.limits.retreat_distance_m;
  out["limits"] = l;
  return out;
}

json::Value check_comedi(const RigConfig& rig, const physics::Params& params) {
  std::unique_ptr<haptics::Daq> daq;
  if (rig.device == "sim") {
    haptics::SimulatedDaqOptions o;
    o.world.initial_gap_m = 2e-6;
    daq = std::make_unique<haptics::SimulatedDaq>(params, o);
  } else {
    daq = haptics::open_comedi_daq(rig.device, rig.daq_calibration);
  }
  const haptics::DaqBoardInfo& board = daq->info();
  haptics::check_rig_channels(rig, board);
  json::Value out = common_json(rig);
  out["kind"] = "comedi";
  json::Value b;
  b["device"] = board.device;
  b["driver"] = board.driver;
  b["board"] = board.board;
  b["simulated"] = board.simulated;
  json::Array subs;
  for (std::size_t i = 0; i < board.subdevices.size(); ++i) {
    const auto& s = board.subdevices[i];
    json::Value v;
    v["index"] = static_cast<int>(i);
    v["kind"] = haptics::subdevice_kind_name(s.kind);
    v["channels"] = s.channels;
    v["maxdata"] = static_cast<unsigned long>(s.maxdata);
    json::Array ranges;
    for (const auto& r : s.ranges) ranges.emplace_back(json::Array{r.min_V, r.max_V});
    v["ranges_V"] = json::Value(ranges);
    if (s.conversion_time_s > 0) v["conversion_time_s"] = s.conversion_time_s;
    subs.push_back(v);
  }
  b["subdevices"] = json::Value(subs);
  out["board"] = b;
  // The channels, and one reading of every input (reading moves nothing).
  const char* axes[3] = {"x", "y", "z"};
  json::Value channels, readings;
  std::vector<DaqChannel> inputs;
  for (int i = 0; i < 3; ++i) {
    channels[std::string(axes[i]) + "_reference"] = channel_json(board, rig.axes[i].reference, rig.axes[i].reference_m_per_V);
    channels[std::string(axes[i]) + "_sensor"] = channel_json(board, rig.axes[i].sensor, rig.axes[i].sensor_m_per_V);
    inputs.push_back(rig.axes[i].sensor);
  }
  channels["deflection"] = channel_json(board, rig.deflection, 0);
  inputs.push_back(rig.deflection);
  channels["offset"] = rig.has_offset_channel ? channel_json(board, rig.offset, 0) : json::Value(nullptr);
  out["channels"] = channels;
  daq->prepare(inputs);
  double v[4];
  const bool ok = daq->read_V(inputs.data(), inputs.size(), v);
  for (int i = 0; i < 3; ++i) {
    readings[std::string(axes[i]) + "_sensor_V"] = v[i];
    readings[std::string(axes[i]) + "_m"] = rig.axes[i].sensor_m_per_V * v[i];
  }
  readings["deflection_V"] = v[3];
  readings["ok"] = ok;
  out["readings"] = readings;
  out["stage_travel_m"] = rig.stage_travel_m;
  return out;
}

json::Value check_nanonis(const RigConfig& rig, const haptics::SlaveSpec& spec) {
  namespace fn = nanonis::fn;
  const std::string where = "nanonis://" + spec.host + ":" + std::to_string(spec.port);
  json::Value out = common_json(rig);
  out["kind"] = "nanonis";
  try {
    nanonis::Client c(spec.host, spec.port, 2.0);
    const auto names = c.call<fn::SignalsNamesGet>({}).names;
    const auto index_of = [&](const std::string& name) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
      throw InputError(where + ": the controller has no signal '" + name + "' (rig key " +
                       (name == rig.nanonis.z_signal ? "z_signal" : "deflection_signal") + ")");
    };
    const int zi = index_of(rig.nanonis.z_signal), di = index_of(rig.nanonis.deflection_signal);
    const auto limits = c.call<fn::ZCtrlLimitsGet>({});
    const auto vals = c.call<fn::SignalsValsGet>({{zi, di}, 0}).values;
    const auto xy = c.call<fn::FolMeXYPosGet>({0});
    json::Value ctl;
    ctl["address"] = where;
    ctl["signals"] = static_cast<int>(names.size());
    ctl["z_signal_index"] = zi;
    ctl["deflection_signal_index"] = di;
    ctl["z_limits_m"] = json::Array{limits.low_m, limits.high_m};
    ctl["z_controller_on"] = c.call<fn::ZCtrlOnOffGet>({}).value == 1;
    ctl["latency_ms"] = c.last_latency_s() * 1e3;
    out["controller"] = ctl;
    json::Value readings;
    readings["z_m"] = vals.size() > 0 ? vals[0] : NAN;
    readings["deflection_V"] = vals.size() > 1 ? vals[1] : NAN;
    readings["x_m"] = xy.x_m;
    readings["y_m"] = xy.y_m;
    out["readings"] = readings;
  } catch (...) {
    nanonis::rethrow_as_input_error(where);
  }
  return out;
}

}  // namespace

int cmd_rig(const Argv& argv) {
  Args args("telenano rig", "check --slave comedi:RIG.json|comedi:sim|nanonis://HOST:PORT",
            "Check a rig (docs/rig.md): the rig file validated (keys, values, ranges), its channels and\n"
            "ranges against the board (or its signals against the Nanonis controller), one reading of every\n"
            "input, the bridge constants of Eq. 3.2, the cantilever and the calibration applied. Prints one\n"
            "JSON object; refuses a channel or range the board does not have with one line. Writes nothing\n"
            "to the hardware.");
  args.positional("ACTION", "check");
  args.option("--slave", "SLAVE", std::string(haptics::slave_spec_help()));
  if (!args.parse(argv)) return 0;
  if (args.positional_at(0) != "check") args.fail("unknown action '" + args.positional_at(0) + "' (expected check)");
  if (!args.has("--slave")) args.fail("--slave is required");
  const haptics::SlaveSpec spec = slave_spec(args);
  if (spec.kind == haptics::SlaveKind::sim) args.fail("--slave sim is the in-process simulator: no rig to check");
  if (spec.kind == haptics::SlaveKind::net)
    args.fail("--slave " + spec.text + " is a telenano slave-serve: its rig is checked where it runs");
  const std::string path = rig_path_of(spec);
  const RigConfig rig = spec.shipped_rig && spec.calibration.empty()
                            ? haptics::rig_from_json(json::parse_file(path), path)
                            : haptics::load_rig(path, spec.calibration);
  if ((rig.kind == haptics::RigKind::comedi) != (spec.kind == haptics::SlaveKind::comedi))
    throw InputError(path + ": key 'kind' does not match --slave " + spec.text);
  const json::Value out = spec.kind == haptics::SlaveKind::comedi
                              ? check_comedi(rig, physics::load_params(edge::preset_path("thesis-6.7.1")))
                              : check_nanonis(rig, spec);
  std::cout << out.dump_pretty() << "\n";
  return 0;
}

}  // namespace telenano::app
