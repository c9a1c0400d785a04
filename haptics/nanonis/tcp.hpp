// Blocking TCP with deadlines (POSIX sockets), for the Nanonis client and
// server: connect, send everything, receive exactly n bytes, accept; every
// wait is bounded by poll(). Failures are LinkError naming what happened
// (refused, closed by the peer, timed out).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "physics/core/no_copy.hpp"

namespace telenano::nanonis {

class LinkError : public std::runtime_error {
 public:
  enum class Kind { failed, closed, timeout };
  LinkError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

class TcpStream : core::NoCopy {
 public:
  TcpStream() = default;
  explicit TcpStream(int fd) : fd_(fd) {}
  ~TcpStream() { close(); }
  TcpStream(TcpStream&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  TcpStream& operator=(TcpStream&& o) noexcept;

  // TCP_NODELAY on (small requests go out at once).
  static TcpStream connect(const std::string& host, int port, double timeout_s);
  void send_all(const std::uint8_t* data, std::size_t n, double timeout_s);
  void recv_exact(std::uint8_t* data, std::size_t n, double timeout_s);
  // True when bytes (or the peer's close) are waiting, within timeout_s.
  bool readable(double timeout_s) const;
  void close() noexcept;
  // Wakes a thread blocked on this socket (it then fails with "closed").
  void shutdown() noexcept;
  bool open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
};

class TcpListener : core::NoCopy {
 public:
  // Binds host:port (port 0: the system picks one) and listens.
  TcpListener(const std::string& host, int port);
  ~TcpListener();
  int port() const noexcept { return port_; }
  // A connection, or nullopt when none came within timeout_s.
  std::optional<TcpStream> accept(double timeout_s);

 private:
  int fd_ = -1, port_ = 0;
};

}  // namespace telenano::nanonis
