#include "haptics/link/sockets.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "physics/core/error.hpp"

namespace telenano::link {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

std::string system_reason() { return std::strerror(errno); }

int poll_one(int fd, short events, double timeout_s) {
  pollfd p{fd, events, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999);
  const int r = ::poll(&p, 1, ms);
  return r > 0 ? p.revents : 0;
}

int port_of(int fd) {
  SocketAddress a;
  a.size = sizeof a.storage;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a.storage), &a.size);
  return a.port();
}

}  // namespace

std::string SocketAddress::text() const {
  char host[INET6_ADDRSTRLEN] = "?";
  if (storage.ss_family == AF_INET)
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(&storage)->sin_addr, host, sizeof host);
  else if (storage.ss_family == AF_INET6)
    ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(&storage)->sin6_addr, host, sizeof host);
  return std::string(host) + ":" + std::to_string(port());
}

int SocketAddress::port() const {
  if (storage.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in*>(&storage)->sin_port);
  if (storage.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6*>(&storage)->sin6_port);
  return 0;
}

bool SocketAddress::same_host(const SocketAddress& o) const {
  if (storage.ss_family != o.storage.ss_family) return false;
  if (storage.ss_family == AF_INET)
    return reinterpret_cast<const sockaddr_in*>(&storage)->sin_addr.s_addr ==
           reinterpret_cast<const sockaddr_in*>(&o.storage)->sin_addr.s_addr;
  if (storage.ss_family == AF_INET6)
    return std::memcmp(&reinterpret_cast<const sockaddr_in6*>(&storage)->sin6_addr,
                       &reinterpret_cast<const sockaddr_in6*>(&o.storage)->sin6_addr, sizeof(in6_addr)) == 0;
  return false;
}

SocketAddress resolve(const HostPort& where, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  if (passive) hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(where.port);
  const int rc = ::getaddrinfo(where.host.c_str(), port.c_str(), &hints, &found);
  if (rc != 0 || !found)
    throw InputError("cannot resolve '" + where.host + "': " + (rc ? ::gai_strerror(rc) : "no address"));
  SocketAddress a;
  std::memcpy(&a.storage, found->ai_addr, found->ai_addrlen);
  a.size = found->ai_addrlen;
  ::freeaddrinfo(found);
  return a;
}

// ---- UDP --------------------------------------------------------------------------------

UdpSocket::UdpSocket(const HostPort& where) {
  const SocketAddress a = resolve(where, true);
  fd_ = ::socket(a.storage.ss_family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError("udp socket: " + system_reason());
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a.storage), a.size) != 0) {
    const std::string why = system_reason();
    ::close(fd_);
    throw InputError("cannot bind UDP " + where.host + ":" + std::to_string(where.port) + ": " + why);
  }
  set_nonblocking(fd_);
  port_ = port_of(fd_);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::send_to(const SocketAddress& to, const std::uint8_t* data, std::size_t size) noexcept {
  const ssize_t n = ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to.storage), to.size);
  return n == static_cast<ssize_t>(size);
}

long UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity, SocketAddress* from) noexcept {
  SocketAddress a;
  a.size = sizeof a.storage;
  const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&a.storage), &a.size);
  if (n < 0) return -1;
  if (from) *from = a;
  return static_cast<long>(n);
}

bool UdpSocket::wait(double timeout_s) noexcept { return poll_one(fd_, POLLIN, timeout_s) & POLLIN; }

// ---- TCP --------------------------------------------------------------------------------

TcpStream::TcpStream(const HostPort& where, double timeout_s) {
  const SocketAddress a = resolve(where);
  fd_ = ::socket(a.storage.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError("tcp socket: " + system_reason());
  set_nonblocking(fd_);
  const int rc = ::connect(fd_, reinterpret_cast<const sockaddr*>(&a.storage), a.size);
  if (rc != 0 && errno != EINPROGRESS) {
    const std::string why = system_reason();
    ::close(fd_);
    throw InputError("cannot connect to " + where.host + ":" + std::to_string(where.port) + ": " + why);
  }
  if (rc != 0) {
    const int ev = poll_one(fd_, POLLOUT, timeout_s);
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
    if (!(ev & POLLOUT) || err != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError("cannot connect to " + where.host + ":" + std::to_string(where.port) + ": " +
                       (err ? std::strerror(err) : "timed out"));
    }
  }
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

TcpStream::~TcpStream() {
  if (fd_ >= 0) ::close(fd_);
}

bool TcpStream::send_all(const std::uint8_t* data, std::size_t n, double timeout_s) noexcept {
  const double deadline = now_s() + timeout_s;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::send(fd_, data + done, n - done, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (k > 0) {
      done += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const double left = deadline - now_s();
    if (left <= 0 || !(poll_one(fd_, POLLOUT, left) & POLLOUT)) return false;
  }
  return true;
}

bool TcpStream::receive_all(std::uint8_t* data, std::size_t n, double timeout_s) noexcept {
  const double deadline = now_s() + timeout_s;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::recv(fd_, data + done, n - done, MSG_DONTWAIT);
    if (k > 0) {
      done += static_cast<std::size_t>(k);
      continue;
    }
    if (k == 0) return false;  // the peer closed
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const double left = deadline - now_s();
    if (left <= 0 || !(poll_one(fd_, POLLIN, left) & (POLLIN | POLLHUP | POLLERR))) return false;
  }
  return true;
}

bool TcpStream::readable(double timeout_s) noexcept {
  return poll_one(fd_, POLLIN, timeout_s) & (POLLIN | POLLHUP | POLLERR);
}

SocketAddress TcpStream::peer() const {
  SocketAddress a;
  a.size = sizeof a.storage;
  ::getpeername(fd_, reinterpret_cast<sockaddr*>(&a.storage), &a.size);
  return a;
}

void TcpStream::shutdown() noexcept {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

TcpListener::TcpListener(const HostPort& where) {
  const SocketAddress a = resolve(where, true);
  fd_ = ::socket(a.storage.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError("tcp socket: " + system_reason());
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a.storage), a.size) != 0 || ::listen(fd_, 8) != 0) {
    const std::string why = system_reason();
    ::close(fd_);
    throw InputError("cannot listen on " + where.host + ":" + std::to_string(where.port) + ": " + why);
  }
  set_nonblocking(fd_);
  port_ = port_of(fd_);
}

TcpListener::~TcpListener() {
  if (fd_ >= 0) ::close(fd_);
}

int TcpListener::accept() noexcept {
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd >= 0) {
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  return fd;
}

}  // namespace telenano::link
