// The link's reliable channel over TCP (docs/network.md "Set-up"): session
// set-up, parameters, commands, scans and images.
//
// Hello (the only clear messages, fixed size, checked byte by byte):
//   client -> server  "TNLH" u8 version, u8 role (1 master, 2 observer), 32-byte nonce
//   server -> client  "TNLS" u8 version, u8 status (0 accepted, 1 busy, 2 full),
//                     u32 session, u16 udp port, 32-byte nonce
// Both ends then derive the session's keys (crypto.hpp) and every further
// message is framed and sealed:
//   u32 length L (= 1 + body + 16), u8 type, body sealed (ChaCha20-Poly1305,
//   the first 5 bytes as associated data, the message counter of that
//   direction as the nonce: a replayed, dropped or reordered message fails).
// Bodies are JSON except `image` (a JSON header line, then the f64 heights)
// and `world` (a JSON header line, then what it announces: pixels, heights).
// A message longer than its direction allows, a bad tag or a JSON error
// ends the connection (the peer learns why when it can: an `error`
// message). Nothing is allocated beyond the message limit.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "haptics/link/crypto.hpp"
#include "haptics/link/link_types.hpp"
#include "haptics/link/sockets.hpp"
#include "physics/core/json.hpp"

namespace telenano::link {

enum class Role : std::uint8_t { master = 1, observer = 2 };

enum class MessageType : std::uint8_t {
  setup = 1,       // master -> server: the session it wants (JSON)
  setup_ok = 2,    // server -> master: the slave, its first state (JSON)
  error = 3,       // either way: why (JSON {"error": "..."}), then the connection ends
  observe = 4,     // observer -> server: its UDP port and rate (JSON)
  observe_ok = 5,  // server -> observer: the session as far as known (JSON)
  command = 6,     // master -> server: {"kind": "reset_faults"}; refused from observers
  reply = 7,       // server -> client: the answer to a command or request (JSON)
  image = 8,       // server -> client: the sample's height map (JSON header line + f64 LE heights)
  image_request = 9,  // client -> server: {"what": "sample"}
  bye = 10,        // either way: the session ends normally (JSON {})
  status = 11,     // server -> clients: the session's summary when it ends (JSON)
  world_request = 12,  // master -> server: a question to a served world (JSON; served_world.hpp); refused from observers
  world = 13,      // server -> master: its answer (a JSON header line, then its bytes)
};

constexpr std::uint32_t kMaxClientMessageBytes = 64u << 10;  // a client never needs more
constexpr std::uint32_t kMaxServerMessageBytes = 64u << 20;  // images
constexpr std::size_t kClientHelloBytes = 4 + 1 + 1 + kHelloNonceBytes;
constexpr std::size_t kServerHelloBytes = 4 + 1 + 1 + 4 + 2 + kHelloNonceBytes;
constexpr std::uint8_t kControlVersion = 1;

enum class HelloStatus : std::uint8_t { accepted = 0, busy = 1, full = 2 };

struct ClientHello {
  Role role = Role::master;
  std::uint8_t nonce[kHelloNonceBytes] = {};
};
struct ServerHello {
  HelloStatus status = HelloStatus::accepted;
  std::uint32_t session = 0;
  std::uint16_t udp_port = 0;
  std::uint8_t nonce[kHelloNonceBytes] = {};
};
void encode_hello(const ClientHello& h, std::uint8_t* out);
bool decode_hello(const std::uint8_t* in, ClientHello& h);
void encode_hello(const ServerHello& h, std::uint8_t* out);
bool decode_hello(const std::uint8_t* in, ServerHello& h);

// One sealed, framed direction pair over a TCP stream (owned).
class ControlChannel {
 public:
  ControlChannel(std::unique_ptr<TcpStream> stream, const Key& send_key, const Key& receive_key,
                 std::uint32_t max_receive_bytes);

  // False when the stream fails or times out.
  bool send(MessageType type, const std::string& body, double timeout_s = 2.0);
  bool send_json(MessageType type, const json::Value& body, double timeout_s = 2.0);
  // A whole message within timeout_s. Throws telenano::InputError for a
  // message that is too long, fails its tag (the peer has another key, or it
  // was altered) or is not JSON where JSON is due; returns false when
  // nothing complete arrived in time or the peer closed.
  bool receive(MessageType& type, std::string& body, double timeout_s);
  // receive() and parse the body as a JSON object.
  bool receive_json(MessageType& type, json::Value& body, double timeout_s);
  TcpStream& stream() { return *stream_; }

 private:
  std::unique_ptr<TcpStream> stream_;
  Aead send_, receive_;
  std::uint64_t sent_ = 0, received_ = 0;
  std::uint32_t max_receive_;
};

// The client side of the hello; `keys` out. telenano::InputError (one
// line) when the server does not answer as one, is busy or full.
struct ClientConnection {
  std::unique_ptr<ControlChannel> channel;
  SessionKeys keys;
  std::uint32_t session = 0;
  int udp_port = 0;
};
ClientConnection connect_to_server(const HostPort& server, const Key& key, Role role, double timeout_s);

}  // namespace telenano::link
