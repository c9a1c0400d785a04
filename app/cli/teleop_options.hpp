// The options every `telenano teleop` scenario reads alike (the 1-DOF
// scenarios in cmd_teleop.cpp and push-3d in teleop_push3d.cpp): the
// controller, the simulated duration and the loop rate, with their one set
// of bounds.
#pragma once

#include <string>

#include "app/cli/cli_args.hpp"
#include "haptics/control/controllers.hpp"

namespace telenano::app {

struct TeleopBasics {
  std::string controller_name;  // "vi" | "frs", as given or the scenario's
  haptics::ControllerKind controller = haptics::ControllerKind::ForceReflectingServo;
  double duration_s = 0;
  double rate_hz = 1000;
};

// --controller (default `controller`), --duration-s (default `duration_s`),
// --rate-hz (default 1000); a value out of its bounds fails in one line.
TeleopBasics teleop_basics(const Args& args, haptics::ControllerKind controller, double duration_s);

}  // namespace telenano::app
