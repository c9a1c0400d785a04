// The command-line options of `telenano scaling` (and of the scenarios that
// report a scaling analysis): the slave's and the master's limits of
// Sec. 5.1.1, optionally starting from a parameter preset.
#pragma once

#include <string>

#include "app/cli/cli_args.hpp"
#include "haptics/control/scaling.hpp"

namespace telenano::app {

struct ScalingInputs {
  haptics::SlaveLimits slave;
  haptics::MasterLimits master;
  double feature_length_m = 10e-9;
  std::string preset;  // the parameter set's name (or file), "" when none was given
};

void declare_scaling_options(Args& args);
// Defaults (Sec. 5.1.1), then the preset, then the options.
ScalingInputs read_scaling_options(const Args& args);

}  // namespace telenano::app
