// The task rig across the link (docs/network.md "Assembling across the
// link"): the server's command. It sees with the synthetic OM camera
// (vision, tasks), so it lives in telenano-render (docs/architecture.md).
#pragma once

#include "app/cli/commands.hpp"

namespace telenano::app {

int cmd_task_serve(const Argv& args);

}  // namespace telenano::app
