// `telenano slave-serve`: the slave's side of the network link
// (haptics/link/slave_server.hpp, docs/network.md). Prints one JSON line when
// it listens, one per session when it ends, one when it stops.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/link_cli.hpp"
#include "app/cli/sample_options.hpp"
#include "app/edge/assets.hpp"
#include "haptics/link/slave_server.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/session/tactile_surface.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "physics/core/error.hpp"

namespace telenano::app {

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The simulated slave of a session: the server's preset (or the master's),
// the master's overrides, and the scenario's gap, preload and sample when
// the master names one; otherwise the server's --sample under the tip.
class SimulatorFactory {
 public:
  SimulatorFactory(std::string preset, const core::HeightMap* sample) : preset_(std::move(preset)), sample_(sample) {}

  std::unique_ptr<haptics::SlaveDevice> open(const json::Value& request) {
    auto text = [&](const char* key) -> std::string {
      const json::Value* v = request.find(key);
      return v && v->is_string() ? v->as_string() : std::string();
    };
    std::string preset = text("preset");
    if (!preset_.empty() && !preset.empty() && preset != preset_)
      throw InputError("this slave runs preset '" + preset_ + "', the master asked for '" + preset + "'");
    if (!preset_.empty()) preset = preset_;
    if (preset.empty()) preset = "thesis-6.7.1";
    physics::ParamOverrides overrides;
    if (const std::string set = text("set"); !set.empty()) overrides = physics::parse_overrides(set, "the master's set");
    params_ = physics::load_params(edge::preset_path(preset), overrides);
    haptics::NanoSimulatorOptions options;
    if (const std::string scenario = text("scenario"); !scenario.empty()) {
      const haptics::ScenarioSetup setup = haptics::scenario_setup(scenario);
      options = haptics::scenario_slave_options(setup, params_, surface_);
    } else if (sample_) {
      options.surface = sample_;
      options.x0_m = sample_->xoff_m + sample_->xreal_m / 2;
      options.y0_m = sample_->yoff_m + sample_->yreal_m / 2;
    }
    if (const json::Value* seed = request.find("seed"); seed && seed->is_number())
      options.seed = static_cast<std::uint64_t>(seed->as_number());
    return std::make_unique<haptics::NanoSimulatorSlave>(params_, options);
  }

 private:
  std::string preset_;
  const core::HeightMap* sample_;
  physics::Params params_;
  core::HeightMap surface_;  // a tactile scenario's surface (outlives its session's slave)
};

}  // namespace

int cmd_slave_serve(const Argv& argv) {
  Args args("telenano slave-serve",
            "--listen HOST:PORT [--slave sim] [--preset P] [--sample KIND ...] [--key-file FILE] [--sessions N]",
            "Serve a slave over the network link (docs/network.md): one controlling master at a time\n"
            "(telenano teleop --slave net://HOST:PORT) and up to --max-observers observers (telenano gui\n"
            "--observe HOST:PORT). UDP carries the haptic stream, TCP the set-up, commands and images; every\n"
            "datagram and message is authenticated (ChaCha20-Poly1305, keys from HKDF-SHA256 over the\n"
            "pre-shared key). A listen address beyond loopback requires --key-file. The slave retreats (holds,\n"
            "then moves z away from the sample, latched) when the link dies (3 heartbeats) or the session ends.\n"
            "Prints one JSON line when it listens ({\"listening\", \"tcp_port\", \"udp_port\", ...}), one per\n"
            "session when it ends and one when it stops (SIGINT, SIGTERM, or after --sessions).");
  args.option("--listen", "HOST:PORT", "where to listen (TCP and UDP); PORT 0 picks a free one (default 127.0.0.1:0)")
      .option("--slave", "sim", "the slave served: sim, the Nano Simulator (rig slaves: docs/rig.md, when built)")
      .option("--preset", "NAME", "the simulator's parameter set (default: the one the master asks for)")
      .option("--sessions", "N", "stop after N master sessions (default: serve until stopped)")
      .option("--max-observers", "N", "observers served at once, 0 to 64 (default 8)")
      .option("--observer-rate-hz", "R", "frames per second to each observer, 1 to 200 (default 30)")
      .option("--key-file", "FILE", "pre-shared key, 64 hex digits, mode 600 (required beyond loopback)")
      .option("--sample", "KIND", "a virtual sample under the tip (" + sample_kind_help() + ")")
      .option("--record-dir", "DIR", "record each master session at the slave to DIR/session-ID.tnrec (telenano replay)");
  add_sample_options(args);
  if (!args.parse(argv)) return 0;
  const link::HostPort listen = link::parse_host_port(args.str("--listen", "127.0.0.1:0"), "--listen", true);
  const std::string slave = args.str("--slave", "sim");
  if (slave != "sim")
    args.fail("--slave " + slave + ": this build serves the simulator only (the rig's slaves come with docs/rig.md)");

  link::SlaveServerConfig config;
  config.listen = listen;
  config.key = link_key(args, listen.host == "0.0.0.0" || listen.host == "::" ? "any" : listen.host, "--listen");
  config.key_source = args.has("--key-file") ? "file" : "loopback";
  config.sessions = static_cast<int>(args.integer("--sessions", 0, 0, 1000000));
  config.max_observers = static_cast<int>(args.integer("--max-observers", 8, 0, 64));
  config.observer_rate_hz = args.number("--observer-rate-hz", 30, 1, 200);
  config.slave_kind = slave;
  if (auto dir = args.opt_str("--record-dir")) {
    if (!std::filesystem::is_directory(*dir)) args.fail("--record-dir " + *dir + ": not a folder");
    config.record_dir = *dir;
  }

  // The sample under the tip (and the observers' image): the surface the tip can reach.
  std::unique_ptr<core::HeightMap> sample;
  if (auto kind = args.opt_str("--sample")) {
    const SampleRequest request = sample_request(*kind, args);
    const physics::Params nominal = physics::load_params(edge::preset_path(args.str("--preset", "thesis-6.7.1")));
    sample = std::make_unique<core::HeightMap>(
        haptics::reachable_surface(request.spec, nominal.tip.radius_m, nominal.tip.half_angle_deg));
  }
  config.sample = sample.get();
  auto factory = std::make_shared<SimulatorFactory>(args.str("--preset"), sample.get());
  config.open_slave = [factory](const json::Value& request) { return factory->open(request); };
  config.report = [](const json::Value& summary) { std::cout << summary.dump() << std::endl; };

  link::SlaveServer server(config);
  json::Value hello;
  hello["listening"] = listen.host + ":" + std::to_string(server.tcp_port());
  hello["tcp_port"] = server.tcp_port();
  hello["udp_port"] = server.udp_port();
  hello["slave"] = slave;
  hello["preset"] = args.has("--preset") ? json::Value(args.str("--preset")) : json::Value(nullptr);
  hello["key"] = config.key_source;
  hello["max_observers"] = config.max_observers;
  hello["pid"] = static_cast<long long>(::getpid());
  hello["record_dir"] = config.record_dir.empty() ? json::Value(nullptr) : json::Value(config.record_dir);
  std::cout << hello.dump() << std::endl;

  g_stop.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  server.run(g_stop);
  json::Value bye;
  bye["stopped"] = true;
  bye["sessions"] = server.sessions_served();
  bye["datagrams"] = link::counters_json(server.counters(), true);
  bye["refused_connections"] = server.refused_connections();
  bye["refused_commands"] = server.refused_commands();
  std::cout << bye.dump() << std::endl;
  return 0;
}

}  // namespace telenano::app
