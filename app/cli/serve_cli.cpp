#include "app/cli/serve_cli.hpp"

#include <csignal>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "app/cli/link_cli.hpp"

namespace telenano::app {

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

void add_serve_options(Args& args) {
  args.option("--listen", "HOST:PORT", "where to listen (TCP and UDP); PORT 0 picks a free one (default 127.0.0.1:0)")
      .option("--sessions", "N", "stop after N master sessions (default: serve until stopped)")
      .option("--max-observers", "N", "observers served at once, 0 to 64 (default 8)")
      .option("--observer-rate-hz", "R", "frames per second to each observer, 1 to 200 (default 30)")
      .option("--key-file", "FILE", "pre-shared key, 64 hex digits, mode 600 (required beyond loopback)")
      .option("--record-dir", "DIR", "record each master session at the slave to DIR/session-ID.tnrec (telenano replay)");
}

link::SlaveServerConfig serve_config(const Args& args) {
  link::SlaveServerConfig config;
  config.listen = link::parse_host_port(args.str("--listen", "127.0.0.1:0"), "--listen", true);
  const std::string& host = config.listen.host;
  config.key = link_key(args, host == "0.0.0.0" || host == "::" ? "any" : host, "--listen");
  config.key_source = args.has("--key-file") ? "file" : "loopback";
  config.sessions = static_cast<int>(args.integer("--sessions", 0, 0, 1000000));
  config.max_observers = static_cast<int>(args.integer("--max-observers", 8, 0, 64));
  config.observer_rate_hz = args.number("--observer-rate-hz", 30, 1, 200);
  if (auto dir = args.opt_str("--record-dir")) {
    if (!std::filesystem::is_directory(*dir)) args.fail("--record-dir " + *dir + ": not a folder");
    config.record_dir = *dir;
  }
  config.report = [](const json::Value& summary) { std::cout << summary.dump() << std::endl; };
  return config;
}

int run_slave_server(const link::SlaveServerConfig& config, const std::string& slave_text, const json::Value& extra) {
  link::SlaveServer server(config);
  json::Value hello;
  hello["listening"] = config.listen.host + ":" + std::to_string(server.tcp_port());
  hello["tcp_port"] = server.tcp_port();
  hello["udp_port"] = server.udp_port();
  hello["slave"] = slave_text;
  if (extra.is_object())
    for (const auto& [k, v] : extra.as_object()) hello[k] = v;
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
