// Parameter sets on the command line: --preset NAME (assets/params/NAME.json)
// or --params FILE, then --set key=value[,key=value...], then the named
// options of a command (e.g. `contact --radius-m` for tip_radius_m). Every
// value is validated like the file (physics/params/params.hpp).
#pragma once

#include <vector>

#include "app/cli/cli_args.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

// A command option that sets one parameter key, e.g. {"--radius-m", "tip_radius_m"}.
struct NamedParam {
  const char* option;
  const char* key;
};

// Declares --preset, --params and --set on `args`.
void add_param_options(Args& args);
// True when --preset or --params was given.
bool has_param_source(const Args& args);
// The overrides of --set and of the named options that were given (in that
// order, so a named option wins over --set).
physics::ParamOverrides param_overrides(const Args& args, const std::vector<NamedParam>& named = {});
// Loads the set from --params or --preset (exactly one; a usage error
// otherwise) with the overrides applied.
physics::Params params_from_args(const Args& args, const std::vector<NamedParam>& named = {});

}  // namespace telenano::app
