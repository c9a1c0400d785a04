// What the servers of the link share on the command line (docs/network.md):
// slave-serve and task-serve take the same --listen, --key-file,
// --sessions, --max-observers, --observer-rate-hz and --record-dir, print
// the same JSON lines (one when listening, one per session, one when they
// stop) and stop the same way (SIGINT, SIGTERM, or after --sessions).
#pragma once

#include <string>

#include "app/cli/cli_args.hpp"
#include "haptics/link/slave_server.hpp"
#include "physics/core/json.hpp"

namespace telenano::app {

void add_serve_options(Args& args);
// The server's configuration from those options (the slave it opens is the caller's).
link::SlaveServerConfig serve_config(const Args& args);
// Serves until stopped: the listening line (with `hello`'s keys added), the
// sessions' lines, the last line. Returns the exit code.
int run_slave_server(const link::SlaveServerConfig& config, const std::string& slave_text, const json::Value& hello);

}  // namespace telenano::app
