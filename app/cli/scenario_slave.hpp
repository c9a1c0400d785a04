// The slave a teleoperation scenario drives, for `telenano teleop` and the
// desktop app's session alike (one place that opens it): nothing for sim
// (the session builds its own Nano Simulator), a rig or a Nanonis
// controller opened by the slave factory (slave_cli.hpp; approached to the
// scenario's gap first, docs/rig.md), or a telenano slave-serve across the
// link (link_cli.hpp, docs/network.md).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app/cli/link_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/session/teleoperator.hpp"

namespace telenano::app {

struct ScenarioSlave {
  haptics::SlaveSpec spec;
  std::unique_ptr<CliSlave> rig;    // comedi:..., nanonis://...
  std::unique_ptr<NetSession> net;  // net://...
  // Set for a rig (not in a dry run: nothing moves): approach it first.
  std::optional<haptics::ApproachConfig> approach;
  haptics::SlaveSafetyLimits limits;

  // The slave to drive (null: the session's own Nano Simulator).
  haptics::SlaveDevice* device() const;
  // A link slave watches the teleoperator's record (nothing for the others).
  std::function<void(haptics::Teleoperator&)> attach() const;
  // The link's goodbye (net://; idempotent). A rig's outputs are left safe
  // when this object goes (its status stays readable until then).
  void close();
};

// Opens the slave of `slave` (and `link` for net://) for `setup`: `params`
// is the nominal set, `sim` the in-process simulator's options (a
// simulated board puts the same simulator behind its volts; they must
// outlive the slave), `set` the scenario's overrides a slave-serve applies.
// telenano::InputError (one line) when it cannot.
std::unique_ptr<ScenarioSlave> open_scenario_slave(const SlaveOptions& slave, const LinkOptions& link,
                                                   const haptics::ScenarioSetup& setup, const physics::Params& params,
                                                   const haptics::NanoSimulatorOptions& sim, const std::string& set);

}  // namespace telenano::app
