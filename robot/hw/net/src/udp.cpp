#include "vfreg/robot/hw/net/udp.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace vfreg::robot::net {

std::string Endpoint::str() const {
  char ip[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &addr.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(port());
}

Endpoint resolve(const std::string& host, int port, const std::string& what) {
  if (host.empty()) throw std::runtime_error(what + ": no host");
  if (port < 0 || port > 65535) throw std::runtime_error(what + ": port out of range");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (::getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
    throw std::runtime_error(what + ": cannot resolve '" + host + "'");
  Endpoint e;
  std::memcpy(&e.addr, res->ai_addr, sizeof e.addr);
  ::freeaddrinfo(res);
  e.addr.sin_port = htons(static_cast<std::uint16_t>(port));
  return e;
}

HostPort split_host_port(const std::string& s, int default_port, const std::string& what) {
  const std::size_t colon = s.rfind(':');
  if (colon == std::string::npos) {
    if (default_port < 0) throw std::runtime_error(what + ": expected HOST:PORT");
    return {s, default_port};
  }
  const std::string port = s.substr(colon + 1);
  if (port.empty() || port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5)
    throw std::runtime_error(what + ": the port '" + port + "' is not a number");
  return {s.substr(0, colon), std::stoi(port)};
}

Endpoint resolve(const std::string& host_port, const std::string& what) {
  const HostPort h = split_host_port(host_port, -1, what);
  return resolve(h.host, h.port, what);
}

UdpSocket::UdpSocket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void UdpSocket::bind(const Endpoint& local, const std::string& what) {
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.addr), sizeof local.addr) != 0)
    throw std::runtime_error(what + ": cannot listen on " + local.str() + ": " + std::strerror(errno));
}

void UdpSocket::connect(const Endpoint& peer, const std::string& what) {
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer.addr), sizeof peer.addr) != 0)
    throw std::runtime_error(what + ": " + std::strerror(errno));
}

void UdpSocket::set_receive_timeout(double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(seconds);
  tv.tv_usec = static_cast<suseconds_t>((seconds - static_cast<double>(tv.tv_sec)) * 1e6);
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

void UdpSocket::set_receive_buffer(int bytes) {
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
}

long UdpSocket::receive(void* buf, std::size_t n, Endpoint* from, bool* truncated) {
  return receive_flags(buf, n, from, truncated, 0);
}

long UdpSocket::try_receive(void* buf, std::size_t n, Endpoint* from, bool* truncated) {
  return receive_flags(buf, n, from, truncated, MSG_DONTWAIT);
}

long UdpSocket::receive_flags(void* buf, std::size_t n, Endpoint* from, bool* truncated, int flags) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  // MSG_TRUNC: the datagram's real length comes back, so an oversized one is seen as such.
  const ssize_t r = ::recvfrom(fd_, buf, n, MSG_TRUNC | flags, reinterpret_cast<sockaddr*>(&a), &len);
  if (r < 0) return -1;
  if (from) from->addr = a;
  if (truncated) *truncated = static_cast<std::size_t>(r) > n;
  return static_cast<long>(static_cast<std::size_t>(r) > n ? n : static_cast<std::size_t>(r));
}

bool UdpSocket::send(const void* buf, std::size_t n) {
  return ::send(fd_, buf, n, MSG_NOSIGNAL) == static_cast<ssize_t>(n);
}

bool UdpSocket::send_to(const void* buf, std::size_t n, const Endpoint& to) {
  return ::sendto(fd_, buf, n, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to.addr),
                  sizeof to.addr) == static_cast<ssize_t>(n);
}

Endpoint UdpSocket::local() const {
  Endpoint e;
  socklen_t len = sizeof e.addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&e.addr), &len);
  return e;
}

}  // namespace vfreg::robot::net
