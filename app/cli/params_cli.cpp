#include "app/cli/params_cli.hpp"

#include <stdexcept>

#include "app/edge/assets.hpp"

namespace telenano::app {

void add_param_options(Args& args) {
  args.option("--preset", "NAME", "parameter preset assets/params/NAME.json (e.g. thesis-6.3.4)")
      .option("--params", "FILE", "parameter file (JSON, format in docs/physics.md) instead of a preset")
      .option("--set", "KEY=VALUE[,...]", "override parameters of the set, validated like the file");
}

void add_named_params(Args& args, const std::vector<NamedParam>& named) {
  for (const NamedParam& n : named)
    if (n.doc)
      args.option(n.option, n.value_name, std::string(n.doc) + " (" + n.key + (n.note ? std::string("; ") + n.note : "") + ")");
}

const NamedParam& named_param(const std::vector<NamedParam>& named, const std::string& option) {
  for (const NamedParam& n : named)
    if (option == n.option) return n;
  throw std::logic_error("no named option " + option);
}

bool has_param_source(const Args& args) { return args.has("--preset") || args.has("--params"); }

physics::ParamOverrides param_overrides(const Args& args, const std::vector<NamedParam>& named) {
  physics::ParamOverrides out;
  if (auto set = args.opt_str("--set")) out = physics::parse_overrides(*set);
  for (const auto& n : named)
    if (auto v = args.opt_str(n.option))
      out.push_back(physics::raw_param_from_text(n.key, *v, std::string("command line ") + n.option));
  return out;
}

physics::Params params_from_args(const Args& args, const std::vector<NamedParam>& named) {
  if (args.has("--preset") && args.has("--params")) args.fail("give --preset or --params, not both");
  std::string path;
  if (auto p = args.opt_str("--params"))
    path = *p;
  else if (auto name = args.opt_str("--preset"))
    path = edge::preset_path(*name);
  else
    args.fail("a parameter set is needed: --preset NAME or --params FILE");
  return physics::load_params(path, param_overrides(args, named));
}

}  // namespace telenano::app
