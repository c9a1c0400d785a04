// The slave's side of the socket link: `telenano slave-serve` (docs/network.md).
// One controlling master at a time and up to `max_observers` observers.
// Three threads:
//  - control (the caller of run()): accepts TCP connections, answers hellos
//    (a master while one is connected: busy; observers beyond the limit:
//    full), reads the sealed set-up, opens the slave for the session,
//    starts and stops the session's loop, serves commands (the master's;
//    observers' are refused and counted) and image requests, and reports
//    each session's summary when it ends;
//  - link: every datagram in and out (UDP): authenticates and drops what is
//    not fresh and authentic (counted), hands the master's stream to the
//    loop and the loop's stream to the master, and sends the newest
//    observer frame to each observer at the observers' rate (an observer
//    whose socket is full just misses that frame: the session never waits);
//  - the session's loop (haptics FixedRateLoop, real time): the slave end
//    of the session (slave_endpoint.hpp) with its safety; after the master's
//    bye, a closed connection or a dead link it retreats, and the session
//    ends when the retreat is complete.
// Memory is bounded whatever a peer sends: fixed queues, capped message
// sizes, a capped number of observers, a bounded read per pass.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "haptics/link/control_channel.hpp"
#include "haptics/link/slave_endpoint.hpp"
#include "haptics/slaves/slave_device.hpp"
#include "physics/core/height_map.hpp"
#include "physics/core/json.hpp"
#include "physics/core/no_copy.hpp"

namespace telenano::link {

struct SlaveServerConfig {
  HostPort listen;                  // TCP and UDP (the same port when free)
  Key key;                          // the pre-shared key
  std::string key_source;           // "loopback" | "file" (for the reports)
  int max_observers = 8;
  double observer_rate_hz = 30;
  int sessions = 0;                 // stop after this many master sessions (0: until stopped)
  double rate_hz = 1000;            // the session loop's rate
  SlaveSafetySettings safety;       // retreat and limits (the force limit: the slave's own, lowered by the master's)
  // Opens the slave for a session from the master's simulator options
  // (telenano::InputError with the reason to refuse it).
  std::function<std::unique_ptr<haptics::SlaveDevice>(const json::Value& simulator)> open_slave;
  std::string slave_kind = "sim";
  // A served world's answers (served_world.hpp) at most this often [1/s].
  double world_rate_hz = 100;
  const core::HeightMap* sample = nullptr;  // sent on image requests (not owned; null: none)
  // Non-empty: each master session is recorded at the slave, one row per
  // tick, to RECORD_DIR/session-ID.tnrec (session_recorder.hpp).
  std::string record_dir;
  // One JSON object per event (session summaries); called on the control thread.
  std::function<void(const json::Value&)> report;
};

class SlaveServer : core::NoCopy {
 public:
  // Binds the sockets; telenano::InputError when it cannot.
  explicit SlaveServer(const SlaveServerConfig& config);
  ~SlaveServer();

  int tcp_port() const noexcept;
  int udp_port() const noexcept;
  // Serves until `stop` turns true or the sessions are done.
  void run(const std::atomic<bool>& stop);

  // Datagrams the server refused outside any session, and in all sessions (any thread).
  LinkCounters counters() const;
  int sessions_served() const noexcept { return sessions_served_.load(); }
  std::uint64_t refused_commands() const noexcept { return refused_commands_.load(); }
  std::uint64_t refused_connections() const noexcept { return refused_connections_.load(); }
  int observers() const;

  struct Impl;

 private:
  bool config_sessions_done() const;
  std::unique_ptr<Impl> impl_;
  std::atomic<int> sessions_served_{0};
  std::atomic<std::uint64_t> refused_commands_{0}, refused_connections_{0};
};

}  // namespace telenano::link
