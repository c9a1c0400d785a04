#include "app/cli/link_cli.hpp"

#include "haptics/link/link_experiment.hpp"
#include "haptics/slaves/slave_factory.hpp"
#include "physics/core/error.hpp"

namespace telenano::app {

void add_link_options(Args& args) {
  args.option("--scheme", link::scheme_names(),
              "with --slave net://: how the loop is closed across the link (default none; docs/network.md)")
      .option("--link-delay-ms", "D", "emulate a network: one-way delay each direction [ms] (0 to 1000)")
      .option("--link-jitter-ms", "J", "emulate: +-J ms of uniform jitter on the delay (at most D)")
      .option("--link-loss", "P", "emulate: loss per datagram each direction, 0 to 0.5")
      .option("--link-seed", "N", "emulate: the seed of the emulator's random numbers (default 1)")
      .option("--key-file", "FILE", "pre-shared key, 64 hex digits, mode 600 (required beyond loopback)");
}

std::optional<link::HostPort> net_slave_address(const std::string& text) {
  // The one --slave parser (haptics/slaves/slave_factory.hpp) knows net://.
  const haptics::SlaveSpec spec = haptics::parse_slave_spec(text);
  if (spec.kind != haptics::SlaveKind::net) return std::nullopt;
  return link::HostPort{spec.host, spec.port};
}

void refuse_link_options_without_net(const Args& args) {
  for (const char* o : {"--scheme", "--link-delay-ms", "--link-jitter-ms", "--link-loss", "--link-seed", "--key-file"})
    if (args.has(o)) args.fail(std::string(o) + " needs --slave net://HOST:PORT");
}

namespace {
std::string key_required(const std::string& host, const std::string& what) {
  return what + " " + host + " is not a loopback address: a --key-file is required (docs/network.md)";
}
}  // namespace

void refuse_remote_without_key(const Args& args, const std::string& host, const std::string& what) {
  if (!args.has("--key-file") && !link::is_loopback_host(host)) args.fail(key_required(host, what));
}

link::Key link_key(const std::optional<std::string>& key_file, const std::string& host, const std::string& what) {
  if (key_file) return link::load_key_file(*key_file);
  if (!link::is_loopback_host(host)) throw InputError(key_required(host, what));
  return link::loopback_key();
}

link::Key link_key(const Args& args, const std::string& host, const std::string& what) {
  refuse_remote_without_key(args, host, what);
  return link_key(args.opt_str("--key-file"), host, what);
}

link::EmulatorConfig link_emulator(const Args& args) {
  link::EmulatorConfig e;
  e.delay_s = args.number("--link-delay-ms", 0, 0, 1000) * 1e-3;
  e.jitter_s = args.number("--link-jitter-ms", 0, 0, 1000) * 1e-3;
  if (e.jitter_s > e.delay_s) args.fail("--link-jitter-ms must not exceed --link-delay-ms");
  e.loss = args.number("--link-loss", 0, 0, 0.5);
  e.seed = static_cast<std::uint64_t>(args.integer("--link-seed", 1, 0, 1ll << 62));
  return e;
}

link::Scheme link_scheme(const Args& args) { return link::parse_scheme(args.str("--scheme", "none")); }

LinkOptions link_options(const Args& args) {
  LinkOptions o;
  o.scheme = link_scheme(args);
  o.emulator = link_emulator(args);
  o.key_file = args.opt_str("--key-file");
  return o;
}

namespace {
// The NetSlave of a session whose scheme, request and local model are set.
void connect(const LinkOptions& o, NetSession& s, link::NetSlaveConfig c) {
  c.server = s.server;
  c.key = link_key(o.key_file, s.server.host, "--slave net://");
  c.emulator = s.emulator;
  if (s.scheme == link::Scheme::model_mediated) c.model = &s.model;
  s.slave = std::make_unique<link::NetSlave>(c);
}
std::unique_ptr<NetSession> new_session(const LinkOptions& o, const link::HostPort& server) {
  auto s = std::make_unique<NetSession>();
  s->server = server;
  s->scheme = o.scheme;
  s->emulator = o.emulator;
  return s;
}
}  // namespace

std::unique_ptr<NetSession> open_net_session(const Args& args, const link::HostPort& server,
                                             const haptics::ScenarioSetup& setup, const physics::Params& params,
                                             const std::string& set) {
  refuse_remote_without_key(args, server.host, "--slave net://");
  return open_net_session(link_options(args), server, setup, params, set);
}

std::unique_ptr<NetSession> open_net_session(const LinkOptions& options, const link::HostPort& server,
                                             const haptics::ScenarioSetup& setup, const physics::Params& params,
                                             const std::string& set) {
  auto s = new_session(options, server);
  link::NetSlaveConfig c;
  c.scheme = link::scenario_scheme_params(setup, s->scheme);
  c.force_limit_N = setup.safety.slave_force_limit_N;
  c.simulator["scenario"] = setup.name;
  c.simulator["preset"] = setup.preset;
  c.simulator["set"] = set;
  if (s->scheme == link::Scheme::model_mediated) s->model = link::scenario_local_model(setup, params, s->model_surface);
  connect(options, *s, c);
  return s;
}

std::unique_ptr<NetSession> open_net_procedure(const Args& args, const link::HostPort& server,
                                               const link::SchemeParams& scheme, const json::Value& simulator,
                                               const physics::Params& params, const haptics::NanoSimulatorOptions& model,
                                               double probe_force_N, bool every_slave_fault) {
  refuse_remote_without_key(args, server.host, "--slave net://");
  const LinkOptions options = link_options(args);
  auto s = new_session(options, server);
  link::NetSlaveConfig c;
  c.scheme = scheme;
  c.scheme.scheme = s->scheme;
  c.simulator = simulator;
  c.every_slave_fault = every_slave_fault;
  s->model.params = &params;
  s->model.options = model;
  s->model.probe_force_N = probe_force_N;
  connect(options, *s, c);
  return s;
}

json::Value link_json(const link::NetSlave& slave, const link::HostPort& server, link::Scheme scheme,
                      const link::EmulatorConfig& emulator) {
  const link::MasterEndpointStats& s = slave.stats();
  json::Value o;
  o["server"] = server.host + ":" + std::to_string(server.port);
  o["scheme"] = link::scheme_name(scheme);
  json::Value rtt;
  rtt["mean"] = s.rtt_count ? json::Value(s.rtt_sum_s / double(s.rtt_count) * 1e3) : json::Value(nullptr);
  rtt["max"] = s.max_rtt_s * 1e3;
  rtt["last"] = s.rtt_s >= 0 ? json::Value(s.rtt_s * 1e3) : json::Value(nullptr);
  o["rtt_ms"] = rtt;
  if (emulator.enabled()) {
    json::Value e;
    e["delay_ms"] = emulator.delay_s * 1e3;
    e["jitter_ms"] = emulator.jitter_s * 1e3;
    e["loss"] = emulator.loss;
    e["seed"] = static_cast<unsigned long long>(emulator.seed);
    o["emulator"] = e;
  }
  o["datagrams"] = link::counters_json(slave.counters(), true);
  o["slave_datagrams"] = s.slave_datagrams;
  o["dead_ticks"] = s.dead_ticks;
  // The faults the slave latched during the session (it retreats after any),
  // as its streams said, and when the master first heard of one.
  json::Array slave_faults;
  for (std::size_t k = 0; k < link::kLinkFaultKinds; ++k)
    if (s.slave_faults_seen & (1u << k)) slave_faults.emplace_back(link::link_fault_name(k));
  o["slave_faults"] = json::Value(slave_faults);
  o["slave_fault_s"] = s.slave_fault_s >= 0 ? json::Value(s.slave_fault_s) : json::Value(nullptr);
  o["slave"] = slave.slave_summary().is_object() ? slave.slave_summary() : json::Value(nullptr);
  return o;
}

}  // namespace telenano::app
