#include "haptics/slaves/slave_factory.hpp"

#include <cstdlib>

#include "haptics/slaves/comedi_daq.hpp"
#include "haptics/slaves/daq_rig_slave.hpp"
#include "haptics/slaves/nanonis_slave.hpp"
#include "haptics/slaves/simulated_daq.hpp"
#include "physics/core/error.hpp"

namespace telenano::haptics {

const char* slave_spec_help() {
  return "sim | comedi:RIG.json | comedi:sim | nanonis://HOST:PORT[?rig=RIG.json&cal=CAL.json] | net://HOST:PORT";
}

const char* slave_kind_name(SlaveKind kind) {
  switch (kind) {
    case SlaveKind::comedi: return "comedi";
    case SlaveKind::nanonis: return "nanonis";
    case SlaveKind::net: return "net";
    case SlaveKind::sim: break;
  }
  return "sim";
}

SlaveSpec parse_slave_spec(const std::string& text) {
  SlaveSpec s;
  s.text = text;
  const auto bad = [&](const std::string& why) -> InputError {
    return InputError("--slave '" + text + "': " + why + " (expected " + slave_spec_help() + ")");
  };
  std::string head = text, query;
  if (const auto q = text.find('?'); q != std::string::npos) head = text.substr(0, q), query = text.substr(q + 1);
  // Options after '?': key=value pairs joined by '&'.
  for (std::size_t at = 0; !query.empty() && at <= query.size();) {
    const std::size_t end = std::min(query.find('&', at), query.size());
    const std::string item = query.substr(at, end - at);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) throw bad("'" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "rig")
      s.rig_path = value;
    else if (key == "cal")
      s.calibration = value;
    else
      throw bad("unknown option '" + key + "' (rig, cal)");
    at = end + 1;
  }
  if (head == "sim") {
    if (!query.empty()) throw bad("the in-process simulator takes no options");
    s.kind = SlaveKind::sim;
  } else if (head.rfind("comedi:", 0) == 0) {
    s.kind = SlaveKind::comedi;
    const std::string path = head.substr(7);
    if (path.empty()) throw bad("comedi: needs a rig file or sim");
    if (!s.rig_path.empty()) throw bad("a comedi slave names its rig file after 'comedi:', not with rig=");
    s.shipped_rig = path == "sim";
    if (!s.shipped_rig) s.rig_path = path;
  } else if (head.rfind("nanonis://", 0) == 0 || head.rfind("net://", 0) == 0) {
    // HOST:PORT after the scheme; a net:// slave (a telenano slave-serve) takes no options.
    const bool net = head.rfind("net://", 0) == 0;
    s.kind = net ? SlaveKind::net : SlaveKind::nanonis;
    const std::string address = head.substr(net ? 6 : 10);
    if (net && !query.empty()) throw bad("net:// takes no options");
    const auto colon = address.rfind(':');
    if (colon == std::string::npos || colon == 0) throw bad(std::string(net ? "net" : "nanonis") + ":// needs HOST:PORT");
    s.host = address.substr(0, colon);
    if (s.host.size() > 2 && s.host.front() == '[' && s.host.back() == ']') s.host = s.host.substr(1, s.host.size() - 2);
    const std::string port = address.substr(colon + 1);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535) throw bad("port '" + port + "' is not 1..65535");
    s.port = static_cast<int>(p);
    s.shipped_rig = !net && s.rig_path.empty();
  } else {
    throw bad("unknown slave kind");
  }
  return s;
}

RigConfig load_slave_rig(const SlaveSpec& spec, const std::string& rig_path) {
  // A shipped rig file gets no calibration file beside it (assets/ is not
  // where a user's calibrations go): only an explicit cal=.
  RigConfig rig = spec.shipped_rig && spec.calibration.empty() ? rig_from_json(json::parse_file(rig_path), rig_path)
                                                               : load_rig(rig_path, spec.calibration);
  const RigKind expected = spec.kind == SlaveKind::comedi ? RigKind::comedi : RigKind::nanonis;
  if (rig.kind != expected)
    throw InputError(rig_path + ": key 'kind' is " + (rig.kind == RigKind::comedi ? "comedi" : "nanonis") +
                     ", but --slave asks for a " + slave_kind_name(spec.kind) + " slave");
  return rig;
}

OpenedSlave open_slave(const SlaveSpec& spec, const std::string& rig_path, const SlaveSetup& setup) {
  OpenedSlave out;
  if (spec.kind == SlaveKind::sim) {
    if (!setup.params) throw InputError("--slave sim: no parameter set");
    out.device = std::make_unique<NanoSimulatorSlave>(*setup.params, setup.sim);
    return out;
  }
  if (spec.kind == SlaveKind::net)
    throw InputError("--slave " + spec.text + ": this command does not drive a slave across the network link " +
                     "(teleop and push do; docs/network.md)");
  out.rig = load_slave_rig(spec, rig_path);
  out.has_rig = true;
  if (setup.slew_override_m_per_s > 0)
    out.rig.limits.z_slew_m_per_s = out.rig.limits.xy_slew_m_per_s = setup.slew_override_m_per_s;
  if (spec.kind == SlaveKind::comedi) {
    std::unique_ptr<Daq> daq;
    if (out.rig.device == "sim") {
      SimulatedDaqOptions o;
      o.world = setup.sim;
      o.world.initial_gap_m = setup.simulated_gap_m;
      o.world.preload_N = 0;
      o.world.seed = setup.simulated_seed;
      daq = std::make_unique<SimulatedDaq>(setup.truth, o);
    } else {
      daq = open_comedi_daq(out.rig.device, out.rig.daq_calibration);
    }
    DaqRigOptions o;
    o.x0_m = setup.sim.x0_m, o.y0_m = setup.sim.y0_m;
    o.dry_run = setup.dry_run;
    out.device = std::make_unique<DaqRigSlave>(out.rig, std::move(daq), o);
    return out;
  }
  NanonisSlaveOptions o;
  o.host = spec.host;
  o.port = spec.port;
  o.dry_run = setup.dry_run;
  o.model_params = setup.params;
  o.model = setup.sim;
  out.device = std::make_unique<NanonisSlave>(out.rig, o);
  return out;
}

}  // namespace telenano::haptics
