#pragma once
// One arm's link to a dVRK console's sawSocketStreamer. The streamer is configured with this
// client's address (ip/port in its JSON) and streams the arm's state there each period; it takes
// commands from whoever sent it a datagram last and answers to that address. So the link listens
// on `listen`, learns the streamer's address from the stream, and sends its commands from the same
// socket to it.
//
// Two threads of its own: the receive thread parses each datagram into a latest-value buffer and
// counts what it drops (malformed, unknown, oversized), gaps (lost periods, from the console's
// timestamps), reordering and silences; the send thread sends the latest command at most
// command_rate_hz times a second, while the loops keep writing one. The control loops only call
// feedback() and command(): RT-safe, no socket, no lock.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "vfreg/robot/hw/dvrk/streamer_json.hpp"
#include "vfreg/robot/hw/net/period_estimate.hpp"
#include "vfreg/robot/hw/net/stream_meter.hpp"
#include "vfreg/robot/hw/net/udp.hpp"
#include "vfreg/robot/rt/latest_value.hpp"

namespace vfreg::robot::dvrk {

struct StreamerLinkOptions {
  std::string name = "PSM1";                 // the arm, for messages and statistics
  std::string listen = "127.0.0.1:48051";    // the address the streamer's config names
  std::string flag = "--dvrk-psm-listen";    // for error messages
  double stale_s = 0.05;                     // no datagram this long: a stale trip
  double command_rate_hz = 500.0;            // at most this many command datagrams a second
  // The streamer's Period, from which gaps past 1.5× are losses. 0: measured from the
  // console's own measured_js timestamps (the median of the first 50 steps, then followed).
  double expected_period_s = 0.0;
  // The console's IP (empty: any). The link latches onto the first source whose stream makes
  // the arm ready (ENABLED and homed) and from then on takes only that address and port, until
  // relatch(); datagrams from anyone else are counted as foreign and dropped.
  std::string peer_ip;
  double command_hold_s = 0.1;               // stop sending when no command came for this long
  double hold_repeat_s = 0.05;               // the safe stop's `hold` goes out this often
  int io_priority = 0;  // SCHED_FIFO priority of its I/O threads; 0: normal scheduling
};

// What a link sends: the arm's latest command of one kind.
struct ArmCommand {
  enum class Kind : std::uint8_t { none, servo_jp, servo_cp, servo_jf, servo_ci } kind = Kind::none;
  int joints = 0;
  JointVector a = JointVector::Zero();  // servo_jp: goal; servo_jf: efforts
  JointVector b = JointVector::Zero();  // servo_jp: velocity
  ImpedanceSpec impedance;              // servo_ci
  Pose pose = Pose::Identity();         // servo_cp
  std::int64_t written_ns = 0;          // when the loops wrote it
};

struct LinkStats {
  std::uint64_t received = 0;   // datagrams that updated the arm's state
  std::uint64_t malformed = 0;  // not JSON, or a payload of the wrong shape
  std::uint64_t unknown = 0;    // JSON without any command this client reads
  std::uint64_t oversized = 0;  // longer than the receive buffer
  std::uint64_t lost = 0;       // streamer periods missing between measured_js timestamps
  std::uint64_t reordered = 0;  // a measured_js older than the one before it
  std::uint64_t stale_trips = 0;
  std::uint64_t sent = 0, send_failures = 0, encode_failures = 0;
  std::uint64_t holds_sent = 0;  // the safe stop's void `hold` datagrams
  std::uint64_t foreign = 0;     // datagrams from another address than the console's, dropped
  double period_s = 0.0;         // the console's period as measured (0: not yet)
  double rate_hz = 0.0;         // well-formed datagrams a second, over the last second
};

struct StampedFeedback {
  ArmFeedback arm;
  std::int64_t received_ns = 0;  // monotonic, the last datagram; 0: nothing yet
  // When measured_js / measured_cp last arrived: a stream can go on without one of them.
  std::int64_t measured_js_ns = 0, measured_cp_ns = 0;
};

class StreamerLink {
 public:
  // Binds the listen address; throws std::runtime_error naming the flag and the address.
  explicit StreamerLink(const StreamerLinkOptions& options);
  ~StreamerLink();
  StreamerLink(const StreamerLink&) = delete;
  StreamerLink& operator=(const StreamerLink&) = delete;

  void start();  // not RT
  void stop();   // not RT

  // The control side (one reader, one writer). RT-safe.
  StampedFeedback feedback() { return feedback_.read(); }
  void command(const ArmCommand& c) { command_.write(c); }
  // The safe stop: `last` (written_ns set; kind none for nothing) goes out first, then the arm's
  // void `hold` every hold_repeat_s, until a command written after it ends the hold. RT-safe.
  void hold(const ArmCommand& last);
  // When the first `hold` of the current request went out (monotonic ns); 0: not yet. RT-safe.
  std::int64_t hold_sent_ns() const { return hold_sent_ns_.load(std::memory_order_acquire); }
  // The same feedback for one non-RT reader (readiness checks), beside the loops' own.
  StampedFeedback monitor() { return monitor_.read(); }

  // Any thread.
  LinkStats stats() const;
  // Takes the next source that makes the arm ready as the console again (after a fault is
  // cleared, or a console restarted elsewhere). Any thread.
  void relatch() { relatch_.store(true, std::memory_order_release); }
  bool latched() const { return latched_.load(std::memory_order_acquire); }
  // The console's period as measured (s; 0 until known). Any thread.
  double period_s() const { return period_s_.load(std::memory_order_relaxed); }
  // The same in ns, the configured period (or 2 ms) until it is measured. RT-safe.
  std::int64_t period_ns() const {
    const double p = period_s() > 0.0 ? period_s() : (o_.expected_period_s > 0.0 ? o_.expected_period_s : 0.002);
    return static_cast<std::int64_t>(p * 1e9);
  }
  const StreamerLinkOptions& options() const { return o_; }

 private:
  void receive_loop();
  void send_loop();

  StreamerLinkOptions o_;
  net::UdpSocket socket_;
  std::thread rx_, tx_;
  std::atomic<bool> running_{false};
  rt::LatestValue<StampedFeedback> feedback_, monitor_;
  rt::LatestValue<ArmCommand> command_;
  rt::LatestValue<net::Endpoint> streamer_;  // receive thread → send thread
  std::atomic<bool> streamer_known_{false};
  std::atomic<std::int64_t> hold_requested_ns_{0}, hold_sent_ns_{0};
  std::atomic<bool> latched_{false}, relatch_{false};
  in_addr_t peer_ip_ = 0;  // --dvrk-peer, resolved at construction; 0: any
  std::atomic<double> period_s_{0.0};
  net::StreamMeter meter_;
  std::atomic<std::uint64_t> received_{0}, malformed_{0}, unknown_{0}, oversized_{0}, lost_{0},
      reordered_{0}, sent_{0}, send_failures_{0}, encode_failures_{0}, holds_sent_{0}, foreign_{0};
};

}  // namespace vfreg::robot::dvrk
