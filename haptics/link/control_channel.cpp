#include "haptics/link/control_channel.hpp"

#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::link {

namespace {
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
}  // namespace

void encode_hello(const ClientHello& h, std::uint8_t* out) {
  std::memcpy(out, "TNLH", 4);
  out[4] = kControlVersion;
  out[5] = static_cast<std::uint8_t>(h.role);
  std::memcpy(out + 6, h.nonce, kHelloNonceBytes);
}

bool decode_hello(const std::uint8_t* in, ClientHello& h) {
  if (std::memcmp(in, "TNLH", 4) != 0 || in[4] != kControlVersion) return false;
  if (in[5] != static_cast<std::uint8_t>(Role::master) && in[5] != static_cast<std::uint8_t>(Role::observer)) return false;
  h.role = static_cast<Role>(in[5]);
  std::memcpy(h.nonce, in + 6, kHelloNonceBytes);
  return true;
}

void encode_hello(const ServerHello& h, std::uint8_t* out) {
  std::memcpy(out, "TNLS", 4);
  out[4] = kControlVersion;
  out[5] = static_cast<std::uint8_t>(h.status);
  put_u32(out + 6, h.session);
  out[10] = static_cast<std::uint8_t>(h.udp_port & 0xff);
  out[11] = static_cast<std::uint8_t>(h.udp_port >> 8);
  std::memcpy(out + 12, h.nonce, kHelloNonceBytes);
}

bool decode_hello(const std::uint8_t* in, ServerHello& h) {
  if (std::memcmp(in, "TNLS", 4) != 0 || in[4] != kControlVersion || in[5] > 2) return false;
  h.status = static_cast<HelloStatus>(in[5]);
  h.session = get_u32(in + 6);
  h.udp_port = static_cast<std::uint16_t>(in[10] | in[11] << 8);
  std::memcpy(h.nonce, in + 12, kHelloNonceBytes);
  return true;
}

ControlChannel::ControlChannel(std::unique_ptr<TcpStream> stream, const Key& send_key, const Key& receive_key,
                               std::uint32_t max_receive_bytes)
    : stream_(std::move(stream)), send_(send_key), receive_(receive_key), max_receive_(max_receive_bytes) {}

bool ControlChannel::send(MessageType type, const std::string& body, double timeout_s) {
  std::string frame(5 + body.size() + kAeadTagBytes, '\0');
  auto* p = reinterpret_cast<std::uint8_t*>(frame.data());
  put_u32(p, static_cast<std::uint32_t>(1 + body.size() + kAeadTagBytes));
  p[4] = static_cast<std::uint8_t>(type);
  if (!send_.seal(sent_++, p, 5, reinterpret_cast<const std::uint8_t*>(body.data()), body.size(), p + 5)) return false;
  return stream_->send_all(p, frame.size(), timeout_s);
}

bool ControlChannel::send_json(MessageType type, const json::Value& body, double timeout_s) {
  return send(type, body.dump(), timeout_s);
}

bool ControlChannel::receive(MessageType& type, std::string& body, double timeout_s) {
  std::uint8_t head[5];
  if (!stream_->receive_all(head, 5, timeout_s)) return false;
  const std::uint32_t length = get_u32(head);
  if (length < 1 + kAeadTagBytes || length > max_receive_)
    throw InputError("control channel: a message of " + std::to_string(length) + " bytes (at most " +
                     std::to_string(max_receive_) + ")");
  std::string sealed(length - 1, '\0');
  if (!stream_->receive_all(reinterpret_cast<std::uint8_t*>(sealed.data()), sealed.size(), timeout_s + 5.0))
    return false;
  body.assign(sealed.size() - kAeadTagBytes, '\0');
  if (!receive_.open(received_++, head, 5, reinterpret_cast<const std::uint8_t*>(sealed.data()), body.size(),
                     reinterpret_cast<std::uint8_t*>(body.data())))
    throw InputError("control channel: a message failed authentication (another key, or altered)");
  type = static_cast<MessageType>(head[4]);
  return true;
}

bool ControlChannel::receive_json(MessageType& type, json::Value& body, double timeout_s) {
  std::string text;
  if (!receive(type, text, timeout_s)) return false;
  body = json::parse(text, "control message");
  if (!body.is_object()) throw InputError("control message: not a JSON object");
  return true;
}

ClientConnection connect_to_server(const HostPort& server, const Key& key, Role role, double timeout_s) {
  auto stream = std::make_unique<TcpStream>(server, timeout_s);
  ClientHello hello;
  hello.role = role;
  random_bytes(hello.nonce, kHelloNonceBytes);
  std::uint8_t out[kClientHelloBytes], in[kServerHelloBytes];
  encode_hello(hello, out);
  const std::string where = server.host + ":" + std::to_string(server.port);
  if (!stream->send_all(out, sizeof out, timeout_s)) throw InputError(where + ": the hello could not be sent");
  ServerHello answer;
  if (!stream->receive_all(in, sizeof in, timeout_s) || !decode_hello(in, answer))
    throw InputError(where + ": no telenano slave-serve answered (no hello back)");
  if (answer.status == HelloStatus::busy) throw InputError(where + ": the slave already has a controlling master");
  if (answer.status == HelloStatus::full) throw InputError(where + ": the slave serves no more observers");
  ClientConnection c;
  c.keys = derive_session_keys(key, hello.nonce, answer.nonce);
  c.session = answer.session;
  c.udp_port = answer.udp_port;
  c.channel = std::make_unique<ControlChannel>(std::move(stream), c.keys.client_to_server, c.keys.server_to_client,
                                               kMaxServerMessageBytes);
  return c;
}

}  // namespace telenano::link
