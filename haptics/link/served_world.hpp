// A served slave with more of its world to show than the haptic stream
// carries (docs/network.md "A served world"): the task rig's camera frames,
// its AFM scans, the truth a simulation knows. The slave a server's
// open_slave returns may implement this too; the server then answers the
// master's `world_request` messages with it, one at a time on the control
// thread, at most SlaveServerConfig::world_rate_hz a second (a request
// sooner waits), each answer within the server's message limit. Observers'
// requests are refused and counted, as their commands are.
#pragma once

#include <string>

#include "physics/core/json.hpp"

namespace telenano::link {

class ServedWorld {
 public:
  virtual ~ServedWorld() = default;
  // Control thread, while the session's loop runs the slave: the answer
  // body (a JSON object on one line, a newline, then the bytes it
  // announces). telenano::InputError for a request it cannot answer (sent
  // back as a reply {"ok": false, "error"}; the session goes on).
  virtual std::string answer(const json::Value& request) = 0;
};

// A world answer's parts: the header and the bytes after its line.
// telenano::InputError when `body` has no header line.
struct WorldAnswer {
  json::Value header;
  std::string bytes;
};
WorldAnswer split_world_answer(const std::string& body);
std::string join_world_answer(const json::Value& header, const std::string& bytes = {});

}  // namespace telenano::link
