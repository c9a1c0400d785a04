#include "app/cli/slave_cli.hpp"

#include <cmath>
#include <iostream>

#include "app/edge/assets.hpp"
#include "physics/core/error.hpp"

namespace telenano::app {

void add_slave_options(Args& args, const std::string& more_kinds) {
  args.option("--slave", "SLAVE", std::string(haptics::slave_spec_help()) + more_kinds + " (default sim; docs/rig.md)")
      .option("--rig-set", "K=V[,...]", "comedi:sim only: the simulated rig's true parameters differ from the set by these")
      .flag("--dry-run", "log every value the slave would write (CSV on stderr) instead of writing it");
}

SlaveOptions slave_options(const Args& args) {
  SlaveOptions o;
  o.slave = args.str("--slave", "sim");
  o.rig_set = args.opt_str("--rig-set");
  o.dry_run = args.has("--dry-run");
  return o;
}

haptics::SlaveSpec slave_spec(const Args& args) { return haptics::parse_slave_spec(args.str("--slave", "sim")); }

bool hardware_slave(const Args& args) { return slave_spec(args).kind != haptics::SlaveKind::sim; }

std::string rig_path_of(const haptics::SlaveSpec& spec) {
  if (!spec.shipped_rig) return spec.rig_path;
  return edge::assets_dir() + (spec.kind == haptics::SlaveKind::comedi ? "/rigs/thesis-daq-sim.json" : "/rigs/nanonis.json");
}

namespace {
// Why the options do not go together ("" when they do).
std::string conflict(const SlaveOptions& o, haptics::SlaveKind kind) {
  if (o.rig_set && kind != haptics::SlaveKind::comedi)
    return "--rig-set applies to the simulated board (--slave comedi:sim) only";
  if (o.dry_run && kind == haptics::SlaveKind::sim) return "--dry-run applies to a hardware slave (comedi:..., nanonis://...)";
  return "";
}
}  // namespace

std::unique_ptr<CliSlave> open_cli_slave(const SlaveOptions& o, const physics::Params& params,
                                         const haptics::NanoSimulatorOptions& sim, double slew_override_m_per_s) {
  auto out = std::make_unique<CliSlave>();
  out->spec = haptics::parse_slave_spec(o.slave);
  if (const std::string why = conflict(o, out->spec.kind); !why.empty()) throw InputError(why);
  haptics::SlaveSetup setup;
  setup.params = &params;
  setup.sim = sim;
  setup.truth = params;
  if (o.rig_set) {
    physics::ParamOverrides overrides;
    const json::Value nominal = physics::params_to_json(params);  // kept: the loop reads into it
    for (const auto& [k, v] : nominal.find("values")->as_object())
      overrides.push_back({k, v, "--rig-set"});
    const physics::ParamOverrides more = physics::parse_overrides(*o.rig_set, "--rig-set");
    overrides.insert(overrides.end(), more.begin(), more.end());
    setup.truth = physics::params_from_overrides(overrides);
  }
  if (o.dry_run) out->dry_run = std::make_unique<haptics::DryRunLog>(std::cerr);
  setup.dry_run = out->dry_run.get();
  setup.slew_override_m_per_s = slew_override_m_per_s;
  out->opened = haptics::open_slave(out->spec, rig_path_of(out->spec), setup);
  return out;
}

std::unique_ptr<CliSlave> open_cli_slave(const Args& args, const physics::Params& params,
                                         const haptics::NanoSimulatorOptions& sim, double slew_override_m_per_s) {
  const SlaveOptions o = slave_options(args);
  if (const std::string why = conflict(o, slave_spec(args).kind); !why.empty()) args.fail(why);
  return open_cli_slave(o, params, sim, slew_override_m_per_s);
}

json::Value slave_json(const haptics::SlaveStatus& s) {
  const auto number_or_null = [](double x) { return std::isfinite(x) ? json::Value(x) : json::Value(nullptr); };
  json::Value out;
  out["kind"] = s.kind;
  out["io_rate_hz"] = s.io_rate_hz;
  out["latency_ms_p50"] = s.latency_p50_s * 1e3;
  out["latency_ms_p99"] = s.latency_p99_s * 1e3;
  out["requests"] = s.requests;
  json::Array faults;
  for (std::size_t k = 0; k < haptics::kSlaveFaultKinds; ++k)
    if (s.faults & (1u << k)) faults.emplace_back(haptics::slave_fault_name(k));
  out["faults"] = json::Value(faults);
  out["fault_message"] = s.fault_message.empty() ? json::Value(nullptr) : json::Value(s.fault_message);
  out["retreated"] = s.retreated;
  out["soft_limit_z_m"] = number_or_null(s.soft_limit_z_m);
  out["model_force_rms_error_N"] = number_or_null(s.model_force_rms_error_N);
  return out;
}

}  // namespace telenano::app
