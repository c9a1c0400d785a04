// Parameter sets on the command line: --preset NAME (assets/params/NAME.json)
// or --params FILE, then --set key=value[,key=value...], then the named
// options of a command (e.g. `contact --radius-m` for tip_radius_m). Every
// value is validated like the file (physics/params/params.hpp).
#pragma once

#include <vector>

#include "app/cli/cli_args.hpp"
#include "physics/params/params.hpp"

namespace telenano::app {

// A command option that sets one parameter key, e.g. {"--radius-m",
// "tip_radius_m", "R", "tip radius"}: declared with the help "DOC (KEY)", or
// "DOC (KEY; NOTE)"; one with no doc is declared by its command (its help
// does not name the key).
struct NamedParam {
  const char* option;
  const char* key;
  const char* value_name = nullptr;
  const char* doc = nullptr;
  const char* note = nullptr;
};

// Declares --preset, --params and --set on `args`.
void add_param_options(Args& args);
// Declares the named options that have a doc, in their order.
void add_named_params(Args& args, const std::vector<NamedParam>& named);
// The named option `option`'s entry (a programming error when absent).
const NamedParam& named_param(const std::vector<NamedParam>& named, const std::string& option);
// True when --preset or --params was given.
bool has_param_source(const Args& args);
// The overrides of --set and of the named options that were given (in that
// order, so a named option wins over --set).
physics::ParamOverrides param_overrides(const Args& args, const std::vector<NamedParam>& named = {});
// Loads the set from --params or --preset (exactly one; a usage error
// otherwise) with the overrides applied.
physics::Params params_from_args(const Args& args, const std::vector<NamedParam>& named = {});

}  // namespace telenano::app
