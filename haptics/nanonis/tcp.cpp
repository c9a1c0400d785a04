#include "haptics/nanonis/tcp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace telenano::nanonis {

namespace {

using Clock = std::chrono::steady_clock;

int ms_left(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left < 0 ? 0 : static_cast<int>(std::min<long long>(left, 1 << 30));
}

Clock::time_point deadline_after(double s) {
  return Clock::now() + std::chrono::microseconds(static_cast<long long>(std::max(0.0, s) * 1e6));
}

// Waits for `events` on fd until the deadline; false on timeout.
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, ms_left(deadline));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) throw LinkError(LinkError::Kind::failed, std::string("poll: ") + std::strerror(errno));
  }
}

}  // namespace

TcpStream& TcpStream::operator=(TcpStream&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

TcpStream TcpStream::connect(const std::string& host, int port, double timeout_s) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (const int e = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); e != 0)
    throw LinkError(LinkError::Kind::failed, where + ": " + ::gai_strerror(e));
  std::string why = "no address";
  const auto deadline = deadline_after(timeout_s);
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int flags = ::fcntl(fd, F_GETFL, 0);
    ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
    int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      if (wait_for(fd, POLLOUT, deadline)) {
        int err = 0;
        socklen_t len = sizeof(err);
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
        r = err == 0 ? 0 : -1;
        errno = err;
      } else {
        errno = ETIMEDOUT;
      }
    }
    if (r == 0) {
      ::fcntl(fd, F_SETFL, flags);
      int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      ::freeaddrinfo(found);
      return TcpStream(fd);
    }
    why = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(found);
  throw LinkError(LinkError::Kind::failed, where + ": cannot connect (" + why + ")");
}

void TcpStream::send_all(const std::uint8_t* data, std::size_t n, double timeout_s) {
  const auto deadline = deadline_after(timeout_s);
  while (n > 0) {
    if (fd_ < 0) throw LinkError(LinkError::Kind::closed, "send: the connection is closed");
    if (!wait_for(fd_, POLLOUT, deadline)) throw LinkError(LinkError::Kind::timeout, "send: timed out");
    const ssize_t r = ::send(fd_, data, n, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (r < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw LinkError(errno == EPIPE || errno == ECONNRESET ? LinkError::Kind::closed : LinkError::Kind::failed,
                      std::string("send: ") + std::strerror(errno));
    }
    data += r, n -= std::size_t(r);
  }
}

void TcpStream::recv_exact(std::uint8_t* data, std::size_t n, double timeout_s) {
  const auto deadline = deadline_after(timeout_s);
  std::size_t got = 0;
  while (got < n) {
    if (fd_ < 0) throw LinkError(LinkError::Kind::closed, "receive: the connection is closed");
    if (!wait_for(fd_, POLLIN, deadline))
      throw LinkError(LinkError::Kind::timeout, "receive: no reply within " + std::to_string(timeout_s) + " s (" +
                                                    std::to_string(got) + " of " + std::to_string(n) + " bytes)");
    const ssize_t r = ::recv(fd_, data + got, n - got, MSG_DONTWAIT);
    if (r == 0) throw LinkError(LinkError::Kind::closed, "receive: the peer closed the connection");
    if (r < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw LinkError(errno == ECONNRESET ? LinkError::Kind::closed : LinkError::Kind::failed,
                      std::string("receive: ") + std::strerror(errno));
    }
    got += std::size_t(r);
  }
}

bool TcpStream::readable(double timeout_s) const {
  return fd_ >= 0 && wait_for(fd_, POLLIN, deadline_after(timeout_s));
}

void TcpStream::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void TcpStream::shutdown() noexcept {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

TcpListener::TcpListener(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string where = host + ":" + std::to_string(port);
  if (const int e = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); e != 0)
    throw LinkError(LinkError::Kind::failed, where + ": " + ::gai_strerror(e));
  std::string why = "no address";
  for (addrinfo* a = found; a && fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 8) == 0) {
      fd_ = fd;
    } else {
      why = std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) throw LinkError(LinkError::Kind::failed, where + ": cannot listen (" + why + ")");
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                     : ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
}

TcpListener::~TcpListener() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<TcpStream> TcpListener::accept(double timeout_s) {
  if (!wait_for(fd_, POLLIN, deadline_after(timeout_s))) return std::nullopt;
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return std::nullopt;
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return TcpStream(fd);
}

}  // namespace telenano::nanonis
