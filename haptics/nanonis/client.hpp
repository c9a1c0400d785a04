// A Nanonis TCP client on one connection: each call sends a request with
// "send response back" set and reads its response, checking it as the
// document asks: the echoed command name (another one: the replies are out
// of order), the header, the body's layout (the function's return arguments
// then the error section, ending the body) and the error status.
//
//   nanonis::Client c("127.0.0.1", 6501, 0.1);
//   c.call<nanonis::fn::ZCtrlOnOffSet>({0});
//   const float z = c.call<nanonis::fn::ZPosGet>({}).value;
//
// Failures are typed: LinkError (tcp.hpp: refused, closed, timed out),
// ProtocolError (malformed, or OutOfOrder), ControllerError (the error
// status was set; its description is the message).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "haptics/nanonis/protocol.hpp"
#include "haptics/nanonis/tcp.hpp"

namespace telenano::nanonis {

class OutOfOrder : public ProtocolError {
 public:
  using ProtocolError::ProtocolError;
};

class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Inside a catch (...): the exception being handled, if it is one of the
// client's failures (LinkError, ProtocolError, ControllerError), thrown
// again as telenano::InputError "WHAT: why" (a rig check, a slave's open);
// any other exception rethrown as it is.
[[noreturn]] void rethrow_as_input_error(const std::string& what);

class Client {
 public:
  Client(const std::string& host, int port, double timeout_s);

  // One request and its response body (return arguments and error section).
  std::vector<std::uint8_t> call_raw(const std::string& command, const std::vector<std::uint8_t>& args);

  template <class Fn>
  typename Fn::Returns call(const typename Fn::Args& args) {
    Writer w;
    args.write(w);
    const std::vector<std::uint8_t> body = call_raw(Fn::name, w.data());
    Reader r(body);
    typename Fn::Returns out;
    ErrorSection error;
    try {
      out = Fn::Returns::read(r);
      error = read_error(r);
    } catch (const ProtocolError& e) {
      // An error reply may carry the error section alone.
      Reader alone(body);
      try {
        error = read_error(alone);
      } catch (const ProtocolError&) {
        throw ProtocolError(std::string(Fn::name) + ": malformed response: " + e.what());
      }
      if (!error.error) throw ProtocolError(std::string(Fn::name) + ": malformed response: " + e.what());
    }
    if (error.error) throw ControllerError(std::string(Fn::name) + ": " + error.description);
    return out;
  }

  double timeout_s() const { return timeout_s_; }
  void set_timeout(double s) { timeout_s_ = s; }
  // The round trip of the last call [s].
  double last_latency_s() const { return last_latency_s_; }
  // Unblocks a call in progress on another thread (it fails with "closed").
  void shutdown() noexcept { stream_.shutdown(); }

 private:
  TcpStream stream_;
  double timeout_s_;
  double last_latency_s_ = 0;
  std::string where_;
};

}  // namespace telenano::nanonis
