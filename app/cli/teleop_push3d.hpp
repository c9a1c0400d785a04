// `telenano teleop --scenario push-3d` (issue 17, "A 3-DOF master"): the
// 3-DOF tele-push scenario (haptics/session/push3d_scenario.hpp) headless:
// the per-axis log CSV, the JSON summary, the session recording.
#pragma once

#include "app/cli/cli_args.hpp"

namespace telenano::app {

// The options cmd_teleop parsed; returns the exit code.
int teleop_push3d(const Args& args);

}  // namespace telenano::app
