// The commands that make pictures: they draw offscreen with GL (render) or
// see with the synthetic OM camera (vision, tasks), so they live in the
// telenano-render executable (docs/architecture.md, "Start-up").
#pragma once

#include "app/cli/commands.hpp"

namespace telenano::app {

int cmd_snapshot(const Argv& args);
int cmd_demo(const Argv& args);
int cmd_assemble(const Argv& args);

}  // namespace telenano::app
