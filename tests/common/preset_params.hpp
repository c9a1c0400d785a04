// A shipped parameter preset (assets/params/NAME.json of this source tree)
// with optional key=value overrides: how the physics tests load the sets
// the thesis' worked examples use.
#pragma once

#include <string>

#include "physics/params/params.hpp"

namespace telenano::test_util {

inline physics::Params preset_params(const std::string& name, const std::string& overrides = "") {
  return physics::load_params(std::string(TELENANO_SOURCE_DIR) + "/assets/params/" + name + ".json",
                              overrides.empty() ? physics::ParamOverrides{} : physics::parse_overrides(overrides));
}

}  // namespace telenano::test_util
