#include "app/scaling_preset.hpp"

#include "physics/error.hpp"

namespace telenano::app {

// Until the parameter loader (physics/params.hpp) is in, presets cannot be read.
void apply_scaling_preset(const std::string& preset, haptics::SlaveLimits&) {
  throw InputError("--preset " + preset + ": parameter presets are not available in this build yet");
}

}  // namespace telenano::app
