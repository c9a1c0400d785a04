// telenano train: the training course on the command line (list, run,
// progress, report, benchmark; docs/training.md).
#pragma once

#include "app/cli/commands.hpp"

namespace telenano::app {

int cmd_train(const Argv& args);

}  // namespace telenano::app
