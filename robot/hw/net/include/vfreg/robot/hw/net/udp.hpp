#pragma once
// IPv4 UDP for the hardware backends: "HOST:PORT" endpoints and a move-only socket. Nothing here
// is real-time: the backends call it from their own I/O threads, never from a control cycle.

#include <netinet/in.h>

#include <cstddef>
#include <string>

namespace vfreg::robot::net {

struct Endpoint {
  sockaddr_in addr{};  // sin_family 0: none
  bool valid() const { return addr.sin_family == AF_INET; }
  int port() const { return ntohs(addr.sin_port); }
  std::string str() const;  // "a.b.c.d:port"
};

struct HostPort {
  std::string host;
  int port = 0;
};
// "HOST:PORT", or "HOST" alone where default_port >= 0 (port 0-65535). Throws std::runtime_error
// starting with `what` (e.g. "--stage 10.0.0.5:9000").
HostPort split_host_port(const std::string& s, int default_port, const std::string& what);

// "HOST:PORT" (a dotted quad or a name, port 0-65535; 0 asks for an ephemeral one where bound).
// Throws std::runtime_error starting with `what`.
Endpoint resolve(const std::string& host_port, const std::string& what);
Endpoint resolve(const std::string& host, int port, const std::string& what);

class UdpSocket {
 public:
  UdpSocket();  // an unbound IPv4 datagram socket; throws std::runtime_error when none is left
  ~UdpSocket();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Throw std::runtime_error starting with `what`, with the system's reason.
  void bind(const Endpoint& local, const std::string& what);
  void connect(const Endpoint& peer, const std::string& what);
  void set_receive_timeout(double seconds);
  void set_receive_buffer(int bytes);

  // A datagram into buf (at most n bytes; `truncated` set when it was longer), or -1 on timeout
  // or error (a refused port on a connected socket included).
  long receive(void* buf, std::size_t n, Endpoint* from = nullptr, bool* truncated = nullptr);
  // The same without waiting: -1 at once when nothing is queued.
  long try_receive(void* buf, std::size_t n, Endpoint* from = nullptr, bool* truncated = nullptr);
  bool send(const void* buf, std::size_t n);  // connected
  bool send_to(const void* buf, std::size_t n, const Endpoint& to);
  Endpoint local() const;

 private:
  long receive_flags(void* buf, std::size_t n, Endpoint* from, bool* truncated, int flags);
  int fd_ = -1;
};

}  // namespace vfreg::robot::net
