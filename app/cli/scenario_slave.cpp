#include "app/cli/scenario_slave.hpp"

#include "physics/core/error.hpp"

namespace telenano::app {

haptics::SlaveDevice* ScenarioSlave::device() const {
  if (net) return net->slave.get();
  if (rig) return &rig->device();
  return nullptr;
}

std::function<void(haptics::Teleoperator&)> ScenarioSlave::attach() const {
  if (!net) return {};
  link::NetSlave* slave = net->slave.get();
  return [slave](haptics::Teleoperator& t) { slave->watch_master(&t.last_record()); };
}

void ScenarioSlave::close() {
  if (net) net->slave->close();
}

std::unique_ptr<ScenarioSlave> open_scenario_slave(const SlaveOptions& slave, const LinkOptions& link,
                                                   const haptics::ScenarioSetup& setup, const physics::Params& params,
                                                   const haptics::NanoSimulatorOptions& sim, const std::string& set) {
  auto out = std::make_unique<ScenarioSlave>();
  out->spec = haptics::parse_slave_spec(slave.slave);
  if (out->spec.kind == haptics::SlaveKind::net) {
    if (slave.dry_run || slave.rig_set) throw InputError("--dry-run and --rig-set apply to a rig, not to net://");
    out->net = open_net_session(link, {out->spec.host, out->spec.port}, setup, params, set);
  } else if (out->spec.kind != haptics::SlaveKind::sim) {
    out->rig = open_cli_slave(slave, params, sim);
    // A dry run writes nothing, so nothing moves: no approach.
    if (!slave.dry_run) out->approach = out->rig->opened.rig.approach;
    out->limits = out->rig->opened.rig.limits;
  } else if (slave.dry_run || slave.rig_set) {
    open_cli_slave(slave, params, sim);  // refuses them on the sim slave, in one line
  }
  return out;
}

}  // namespace telenano::app
