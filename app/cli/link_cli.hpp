// The link's options on the command line (docs/network.md): the master's
// `--slave net://HOST:PORT` with --scheme, the emulator's --link-* and
// --key-file (teleop; push, assemble and the GUI later), the key rule both
// ends share, and the "link" object of the master's JSON output.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/cli/cli_args.hpp"
#include "haptics/link/crypto.hpp"
#include "haptics/link/link_types.hpp"
#include "haptics/link/net_slave.hpp"
#include "haptics/link/scheme.hpp"
#include "haptics/session/scenarios.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

// Declares --scheme, --link-delay-ms, --link-jitter-ms, --link-loss,
// --link-seed and --key-file.
void add_link_options(Args& args);
// Those options as values (a command reads them, the app's chooser fills them).
struct LinkOptions {
  link::Scheme scheme = link::Scheme::none;
  link::EmulatorConfig emulator;           // off unless --link-* are given
  std::optional<std::string> key_file;     // the pre-shared key (loopback: the published one)
};
LinkOptions link_options(const Args& args);
// "net://HOST:PORT" -> the address; nullopt for any other slave text.
std::optional<link::HostPort> net_slave_address(const std::string& slave_text);
// A usage error when a link option is given without a net:// slave.
void refuse_link_options_without_net(const Args& args);
// The pre-shared key: --key-file, or on loopback the published loopback
// key; a non-loopback `host` without --key-file is refused (`what` names
// the option that gave the host).
link::Key link_key(const Args& args, const std::string& host, const std::string& what);
// The rule alone, as the command's usage error (before anything connects).
void refuse_remote_without_key(const Args& args, const std::string& host, const std::string& what);
// The same rule; telenano::InputError for a non-loopback host without a key file.
link::Key link_key(const std::optional<std::string>& key_file, const std::string& host, const std::string& what);
link::EmulatorConfig link_emulator(const Args& args);
link::Scheme link_scheme(const Args& args);

// A scenario's slave across the link: the NetSlave with the scenario's
// scheme parameters, force limit and simulator request (its preset, the
// overrides `set`, its name), the emulator of --link-*, the local model of
// model-mediated teleoperation. telenano::InputError when it cannot connect.
struct NetSession {
  link::HostPort server;
  link::Scheme scheme = link::Scheme::none;
  link::EmulatorConfig emulator;
  core::HeightMap model_surface;
  link::LocalModel model;
  std::unique_ptr<link::NetSlave> slave;
};
std::unique_ptr<NetSession> open_net_session(const LinkOptions& options, const link::HostPort& server,
                                             const haptics::ScenarioSetup& setup, const physics::Params& params,
                                             const std::string& set);
std::unique_ptr<NetSession> open_net_session(const Args& args, const link::HostPort& server,
                                             const haptics::ScenarioSetup& setup, const physics::Params& params,
                                             const std::string& set);
// The same for a procedure (push): the scheme of --scheme with `scheme`'s
// parameters, the slave's own force limit, the simulator request `simulator`
// ({"preset", "set"}), `model` the local model's parameters and options
// (model-mediated; its probe force `probe_force_N`); `every_slave_fault`:
// NetSlaveConfig's (assemble stops on any fault the slave latched).
std::unique_ptr<NetSession> open_net_procedure(const Args& args, const link::HostPort& server,
                                               const link::SchemeParams& scheme, const json::Value& simulator,
                                               const physics::Params& params, const haptics::NanoSimulatorOptions& model,
                                               double probe_force_N, bool every_slave_fault = false);

// {"server", "scheme", "rtt_ms": {"mean", "max", "last"}, "emulator":
//  {"delay_ms", "jitter_ms", "loss", "seed"} (when on), "datagrams": {...},
//  "dead_ticks", "slave_faults": [the slave's latched faults the master heard
//  of: link_dead, non_finite, deflection_saturation, ended, device],
//  "slave_fault_s" (when first; null), "slave": the slave's own summary}.
json::Value link_json(const link::NetSlave& slave, const link::HostPort& server, link::Scheme scheme,
                      const link::EmulatorConfig& emulator);

}  // namespace telenano::app
