// The session set-up message (master -> slave, JSON) and the slave's
// answer, shared by both ends so that each key is written and read in one
// place (docs/network.md "Set-up").
#pragma once

#include "haptics/link/link_types.hpp"
#include "haptics/link/wire.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/core/json.hpp"

namespace telenano::link {

struct SessionRequest {
  SchemeParams scheme;
  double heartbeat_s = 0.05;
  int dead_heartbeats = 3;
  int udp_port = 0;              // where the master receives
  double force_limit_N = 0;      // the session's slave force limit (0: the slave's own)
  json::Value simulator;         // a simulated slave's options (preset, set, initial_gap_m, preload_N, seed)
};
json::Value session_request_json(const SessionRequest& r);
// telenano::InputError naming the key for anything missing or out of range.
SessionRequest parse_session_request(const json::Value& body);

struct SessionReply {
  haptics::SlaveSpecs specs;
  SlaveStream first;             // the slave's state at the start
  double force_limit_N = 0;      // the limit the slave enforces
  std::string slave_kind;        // "sim", ...
};
json::Value session_reply_json(const SessionReply& r);
SessionReply parse_session_reply(const json::Value& body);

}  // namespace telenano::link
