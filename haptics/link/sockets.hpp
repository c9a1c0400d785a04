// Thin POSIX sockets for the link (docs/network.md): a non-blocking UDP
// socket and TCP streams with deadlines. Addresses are resolved once, at
// set-up (getaddrinfo); nothing here logs. Errors at set-up throw
// telenano::InputError naming the address and the system's reason; the
// per-datagram calls are noexcept and report by their return value.
#pragma once

#include <netinet/in.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "haptics/link/link_types.hpp"
#include "physics/core/no_copy.hpp"

namespace telenano::link {

struct SocketAddress {
  sockaddr_storage storage{};
  socklen_t size = 0;
  std::string text() const;  // "HOST:PORT"
  int port() const;
  bool same_host(const SocketAddress& other) const;
};

// HOST:PORT to an address (numeric or a name; the first IPv4/IPv6 result).
SocketAddress resolve(const HostPort& where, bool passive = false);

class UdpSocket : core::NoCopy {
 public:
  // Binds to host:port (port 0: any free port). telenano::InputError on failure.
  explicit UdpSocket(const HostPort& where);
  ~UdpSocket();

  int port() const noexcept { return port_; }
  int fd() const noexcept { return fd_; }
  // False when the datagram could not be handed to the kernel now (full buffer: skipped).
  bool send_to(const SocketAddress& to, const std::uint8_t* data, std::size_t size) noexcept;
  // A datagram if one is waiting: its size (truncated ones are reported
  // larger than `capacity`), -1 when none.
  long receive(std::uint8_t* buffer, std::size_t capacity, SocketAddress* from) noexcept;
  // Wait until readable or timeout; true when readable.
  bool wait(double timeout_s) noexcept;

 private:
  int fd_ = -1, port_ = 0;
};

class TcpStream : core::NoCopy {
 public:
  // Connects within timeout_s. telenano::InputError on failure.
  TcpStream(const HostPort& where, double timeout_s);
  explicit TcpStream(int fd) : fd_(fd) {}  // an accepted connection (owned)
  ~TcpStream();

  int fd() const noexcept { return fd_; }
  // All n bytes before `timeout_s` has passed; false otherwise (the peer closed, an error, too slow).
  bool send_all(const std::uint8_t* data, std::size_t n, double timeout_s) noexcept;
  // Exactly n bytes before the timeout; false otherwise.
  bool receive_all(std::uint8_t* data, std::size_t n, double timeout_s) noexcept;
  // True when there is something to read (or the peer closed) within timeout_s.
  bool readable(double timeout_s) noexcept;
  SocketAddress peer() const;
  void shutdown() noexcept;

 private:
  int fd_ = -1;
};

class TcpListener : core::NoCopy {
 public:
  explicit TcpListener(const HostPort& where);
  ~TcpListener();
  int port() const noexcept { return port_; }
  int fd() const noexcept { return fd_; }
  // A new connection's descriptor, or -1 when none is waiting.
  int accept() noexcept;

 private:
  int fd_ = -1, port_ = 0;
};

}  // namespace telenano::link
