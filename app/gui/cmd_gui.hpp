// telenano gui: the desktop app (also `telenano` alone).
#pragma once

#include "app/cli/commands.hpp"

namespace telenano::app {

int cmd_gui(const Argv& args);

}  // namespace telenano::app
