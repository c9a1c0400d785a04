// An observer of a remote session (docs/network.md "Observers"): connects
// as an observer, receives the slave's frames over UDP at the observers'
// rate and may ask for the sample's image; it cannot command (the server
// refuses and counts it). Single-threaded: poll() drains what arrived and
// keeps the newest frame; an observer that polls late just sees a later
// frame, the session never waits for it.
#pragma once

#include <memory>
#include <string>

#include "haptics/link/control_channel.hpp"
#include "haptics/link/datagram.hpp"
#include "haptics/session/teleop_snapshot.hpp"
#include "physics/core/height_map.hpp"

namespace telenano::link {

class ObserverClient {
 public:
  // telenano::InputError (one line) when the server cannot be observed.
  ObserverClient(const HostPort& server, const Key& key, double timeout_s = 3);

  // Reads every frame waiting (for up to wait_s for the first); true when a
  // new one came. `frame()` is the newest.
  bool poll(double wait_s = 0);
  const ObserverFrame& frame() const { return frame_; }
  std::uint64_t frames() const { return frames_; }
  const LinkCounters& counters() const { return receiver_->counters(); }
  const json::Value& welcome() const { return welcome_; }

  // The sample's height map (telenano::InputError when the slave has none).
  core::HeightMap sample_image();
  // Tries to command the slave; returns the server's answer ({"ok": false, "error": ...}).
  json::Value try_command(const std::string& kind);

 private:
  ClientConnection connection_;
  std::unique_ptr<UdpSocket> udp_;
  std::unique_ptr<DatagramReceiver> receiver_;
  ObserverFrame frame_;
  std::uint64_t frames_ = 0;
  json::Value welcome_;
};

// A frame as one of the loop's log rows (the app's plots and views draw
// it like a local session's): the slave's z relative to `z0_m` (the first
// frame's, so that the positions plot starts at 0 as a local session's
// does), the scaled master and slave, contact from the simulator's flag,
// the link delay as half the slave's round trip.
haptics::TeleopRecord observer_record(const ObserverFrame& frame, double z0_m);

}  // namespace telenano::link
