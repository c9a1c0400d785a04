#include "haptics/nanonis/client.hpp"

#include "physics/core/error.hpp"

namespace telenano::nanonis {

Client::Client(const std::string& host, int port, double timeout_s)
    : stream_(TcpStream::connect(host, port, timeout_s)),
      timeout_s_(timeout_s),
      where_(host + ":" + std::to_string(port)) {}

std::vector<std::uint8_t> Client::call_raw(const std::string& command, const std::vector<std::uint8_t>& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> request = encode_request(command, args, true);
  stream_.send_all(request.data(), request.size(), timeout_s_);
  std::array<std::uint8_t, kHeaderSize> header{};
  stream_.recv_exact(header.data(), header.size(), timeout_s_);
  ResponseHeader h;
  try {
    h = decode_response_header(header);
  } catch (const ProtocolError& e) {
    throw ProtocolError(command + ": malformed response header: " + e.what());
  }
  if (h.command != command)
    throw OutOfOrder(command + ": the reply is to '" + h.command + "' (out of order)");
  std::vector<std::uint8_t> body(static_cast<std::size_t>(h.body_size));
  stream_.recv_exact(body.data(), body.size(), timeout_s_);
  last_latency_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return body;
}

void rethrow_as_input_error(const std::string& what) {
  try {
    throw;
  } catch (const LinkError& e) {
    throw InputError(what + ": " + e.what());
  } catch (const ProtocolError& e) {
    throw InputError(what + ": " + e.what());
  } catch (const ControllerError& e) {
    throw InputError(what + ": " + e.what());
  }
}

}  // namespace telenano::nanonis
