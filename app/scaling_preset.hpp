// Slave limits from a parameter preset (physics/params.hpp, when present).
#pragma once

#include <string>

#include "haptics/scaling.hpp"

namespace telenano::app {

void apply_scaling_preset(const std::string& preset, haptics::SlaveLimits& slave);

}  // namespace telenano::app
