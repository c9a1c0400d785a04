// --slave on the commands that drive a slave (teleop, push, assemble,
// calibrate, rig check; docs/rig.md): the slave named by its text
// (haptics/slaves/slave_factory.hpp), the simulated board's hidden truth
// (--rig-set) and --dry-run, and the "slave" object of their JSON output.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/cli/cli_args.hpp"
#include "haptics/slaves/dry_run.hpp"
#include "haptics/slaves/slave_factory.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

// --slave, --rig-set and --dry-run as values: a command reads them from its
// options (slave_options), the app's slave chooser fills them itself.
struct SlaveOptions {
  std::string slave = "sim";            // the --slave text (slave_factory.hpp)
  std::optional<std::string> rig_set;   // comedi:sim only: K=V,... of the hidden truth
  bool dry_run = false;
};

// Declares --slave, --rig-set and --dry-run; `more_kinds` adds a command's
// own slave kinds to the --slave help (teleop: " | net://HOST:PORT ...").
void add_slave_options(Args& args, const std::string& more_kinds = "");
SlaveOptions slave_options(const Args& args);
// The --slave text parsed (default "sim").
haptics::SlaveSpec slave_spec(const Args& args);
// True when --slave names anything but the in-process simulator.
bool hardware_slave(const Args& args);
// The rig file a spec uses: its own, or the shipped one (assets/rigs).
std::string rig_path_of(const haptics::SlaveSpec& spec);

struct CliSlave {
  std::unique_ptr<haptics::DryRunLog> dry_run;  // outlives the slave (its close() logs)
  haptics::SlaveSpec spec;
  haptics::OpenedSlave opened;
  haptics::SlaveDevice& device() { return *opened.device; }
};

// Opens the slave of --slave. `params` is the nominal set (the sim slave's,
// a local model's); the simulated board's truth is it with --rig-set on top.
// telenano::InputError (one line) when it cannot or the options conflict.
std::unique_ptr<CliSlave> open_cli_slave(const SlaveOptions& options, const physics::Params& params,
                                         const haptics::NanoSimulatorOptions& sim, double slew_override_m_per_s = 0);
// The same from a command's options (a conflict is its usage error).
std::unique_ptr<CliSlave> open_cli_slave(const Args& args, const physics::Params& params,
                                         const haptics::NanoSimulatorOptions& sim, double slew_override_m_per_s = 0);

// {"kind", "io_rate_hz", "latency_ms_p50", "latency_ms_p99", "requests",
//  "faults": [names], "fault_message", "retreated", "soft_limit_z_m",
//  "model_force_rms_error_N"} (null where not known).
json::Value slave_json(const haptics::SlaveStatus& status);

}  // namespace telenano::app
