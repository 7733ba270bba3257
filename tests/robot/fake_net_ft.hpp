#pragma once
// A fake ATI Net F/T on loopback that speaks RDT as the manual describes it: it answers a start
// request by streaming 36-byte big-endian records at its rate to the request's source address,
// numbering records from 1 again on each start, biases on 0x42, stops on 0. Faults to order: drop records, swap neighbours, send garbage, set
// the status word, go silent.

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "vfreg/robot/hw/ati/rdt.hpp"

namespace vfreg::testing {

class FakeNetFt {
 public:
  explicit FakeNetFt(robot::ati::Calibration c, double rate_hz = 1000.0) : cal_(c), rate_(rate_hz) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeNetFt() {
    run_ = false;
    thread_.join();
    ::close(fd_);
  }
  int port() const { return port_; }
  void set_wrench(const robot::Wrench& w) {
    std::lock_guard<std::mutex> l(m_);
    wrench_ = w;
  }
  std::atomic<int> drop_every{0};     // drop each n-th record (0: none)
  std::atomic<bool> swap_pairs{false};  // send records 2k+1 before 2k
  std::atomic<int> garbage_every{0};  // a 17-byte datagram after each n-th record
  std::atomic<std::uint32_t> status{0};
  std::atomic<bool> silent{false};
  std::atomic<int> starts{0}, biases{0}, stops{0}, bad_requests{0};

 private:
  void loop() {
    using clock = std::chrono::steady_clock;
    auto next = clock::now();
    std::uint32_t sequence = 0;
    bool streaming = false;
    while (run_) {
      std::uint8_t buf[64];
      sockaddr_in from{};
      socklen_t len = sizeof from;
      ssize_t n;
      while ((n = ::recvfrom(fd_, buf, sizeof buf, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from),
                             &len)) >= 0) {
        const auto req = robot::ati::decode_request(buf, static_cast<std::size_t>(n));
        if (!req) {
          ++bad_requests;
        } else if (req->command == 2) {
          ++starts;
          peer_ = from;
          sequence = 0;  // the manual: rdt_sequence starts at 1 again on every start request
          if (!streaming) next = clock::now();
          streaming = true;
        } else if (req->command == 0x42) {
          ++biases;
          std::lock_guard<std::mutex> l(m_);
          bias_ = robot::ati::to_counts(wrench_, cal_);
        } else if (req->command == 0) {
          ++stops;
          streaming = false;
        }
        len = sizeof from;
      }
      while (streaming && clock::now() >= next) {  // every record that is due
        next += std::chrono::nanoseconds(static_cast<long long>(1e9 / rate_));
        send_record(++sequence);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  // One sample a record: the RDT and F/T sequences advance together.
  void send_record(std::uint32_t rdt) {
    robot::ati::RdtRecord r;
    r.rdt_sequence = rdt;
    r.ft_sequence = rdt;
    r.status = status.load();
    {
      std::lock_guard<std::mutex> l(m_);
      r.counts = robot::ati::to_counts(wrench_, cal_);
    }
    for (int i = 0; i < 6; ++i) r.counts[i] -= bias_[i];
    if (silent || (drop_every > 0 && rdt % drop_every == 0)) return;
    const auto bytes = robot::ati::encode_record(r);
    if (swap_pairs && rdt % 2 == 1) {
      held_ = bytes;
      holding_ = true;
      return;
    }
    put(bytes.data(), bytes.size());
    if (holding_) put(held_.data(), held_.size()), holding_ = false;
    if (garbage_every > 0 && rdt % garbage_every == 0) {
      const std::uint8_t junk[17] = {1, 2, 3};
      put(junk, sizeof junk);
    }
  }
  void put(const std::uint8_t* p, std::size_t n) {
    ::sendto(fd_, p, n, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  }

  robot::ati::Calibration cal_;
  double rate_;
  int fd_ = -1, port_ = 0;
  sockaddr_in peer_{};
  std::mutex m_;
  robot::Wrench wrench_;
  // The streaming thread's own: the bias it subtracts, a record held back to swap with the next.
  std::array<std::int32_t, 6> bias_{};
  std::array<std::uint8_t, robot::ati::kRecordBytes> held_{};
  bool holding_ = false;
  std::atomic<bool> run_{true};
  std::thread thread_;
};

}  // namespace vfreg::testing
