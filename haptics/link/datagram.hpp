// Sealed datagrams and what a receiver does with them (docs/network.md
// "Security"): the header (wire.hpp) in clear as associated data, the
// payload sealed with ChaCha20-Poly1305 under the direction's session key,
// the sequence number as the nonce. A receiver drops, and counts once:
// anything of the wrong size or framing (malformed), another session
// (wrong_session), a tag that does not verify (unauthenticated), a sequence
// number at or below the newest it accepted (stale: replays and reordered
// datagrams; the haptic stream only wants the newest) and a payload with a
// non-finite value (malformed). Nothing here allocates.
#pragma once

#include <cstddef>
#include <cstdint>

#include "haptics/link/crypto.hpp"
#include "haptics/link/link_types.hpp"
#include "haptics/link/wire.hpp"

namespace telenano::link {

// header + sealed payload + tag into out (at least kMaxDatagramBytes);
// returns the datagram's size (0: the payload does not fit or sealing failed).
std::size_t seal_datagram(Aead& aead, const DatagramHeader& header, const std::uint8_t* payload, std::size_t n,
                          std::uint8_t* out) noexcept;

// A decoded, authentic, fresh datagram.
struct Received {
  DatagramHeader header;
  MasterStream master;   // when header.type == master_stream
  SlaveStream slave;     // slave_stream
  ObserverFrame frame;   // observer_frame
};

class DatagramReceiver {
 public:
  DatagramReceiver(const Key& key, std::uint32_t session) : aead_(key), session_(session) {}
  // True and `out` filled for an accepted datagram; false (counted) otherwise.
  bool receive(const std::uint8_t* in, std::size_t size, Received& out) noexcept;
  const LinkCounters& counters() const noexcept { return counters_; }
  LinkCounters& counters() noexcept { return counters_; }
  std::uint64_t newest_seq() const noexcept { return newest_seq_; }

 private:
  Aead aead_;
  std::uint32_t session_;
  std::uint64_t newest_seq_ = 0;
  LinkCounters counters_;
};

// Sender side: numbers the datagrams and seals them.
class DatagramSender {
 public:
  DatagramSender(const Key& key, std::uint32_t session) : aead_(key), session_(session) {}
  // Fills seq and session of `header`; returns the datagram size (0 on failure).
  std::size_t seal(DatagramHeader header, const std::uint8_t* payload, std::size_t n, std::uint8_t* out) noexcept;
  std::uint64_t last_seq() const noexcept { return seq_; }

 private:
  Aead aead_;
  std::uint32_t session_;
  std::uint64_t seq_ = 0;
};

// Decode a payload of the header's type into `out` (no crypto: the
// in-process link). False when malformed.
bool decode_payload(const DatagramHeader& header, const std::uint8_t* payload, std::size_t n, Received& out) noexcept;

}  // namespace telenano::link
