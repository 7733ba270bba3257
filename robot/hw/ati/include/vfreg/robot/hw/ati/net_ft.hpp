#pragma once
// An ATI Net F/T as vfreg's ForceSensor, over RDT/UDP. Lifecycle: the constructor opens the
// socket (may throw), start() sends the streaming request and starts the receive thread, stop()
// ends both. The receive thread parses each datagram into a latest-value buffer and keeps the
// stream alive (a stream quiet for keepalive_s is requested again, and its numbering tracked
// afresh: the sensor counts from 1 on every start); read() and measured_cf() are RT-safe and never
// touch the socket. A record with a non-zero status word, or no record for stale_s, makes
// measured_cf() invalid (time 0, CRTK) and is counted.

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "vfreg/robot/hw/ati/rdt.hpp"
#include "vfreg/robot/hw/force_sensor.hpp"
#include "vfreg/robot/hw/net/stream_meter.hpp"
#include "vfreg/robot/hw/net/udp.hpp"
#include "vfreg/robot/rt/latest_value.hpp"

namespace vfreg::robot::ati {

struct NetFtOptions {
  std::string host = "127.0.0.1";  // the sensor's address
  int port = kDefaultPort;
  Calibration calibration;
  Pose T_sensor_tip = Pose::Identity();  // the probe tip in the sensor's frame (m)
  bool bias_at_start = false;            // send the sensor's bias command on start()
  double stale_s = 0.05;                 // no record for this long: invalid, a stale trip
  double keepalive_s = 1.0;              // a stream quiet this long is requested again
  int io_priority = 0;  // SCHED_FIFO priority of its receive thread; 0: normal scheduling
  double expected_rate_hz = 1000.0;      // what rate_hz() says before a rate is measured
};

struct NetFtStats {
  std::uint64_t received = 0;   // well-formed records
  std::uint64_t malformed = 0;  // datagrams that are no 36-byte record
  std::uint64_t lost = 0, reordered = 0;
  std::uint64_t status_errors = 0;  // records with a non-zero status word
  std::uint64_t stale_trips = 0;    // times the stream went quiet for stale_s
  double rate_hz = 0.0;             // records per second over the last second
};

class NetFtSensor final : public ForceSensor {
 public:
  // Throws std::runtime_error naming the address when it cannot be resolved or opened.
  explicit NetFtSensor(const NetFtOptions& options);
  ~NetFtSensor() override;
  NetFtSensor(const NetFtSensor&) = delete;
  NetFtSensor& operator=(const NetFtSensor&) = delete;

  void start();  // not RT
  void stop();   // not RT
  void bias();   // not RT: the sensor's bias command (0x42)

  double rate_hz() const override;
  void read(double time) override;                  // RT-safe
  StampedWrench measured_cf() const override { return measured_; }  // RT-safe
  bool faulted() const { return faulted_; }         // after read(): status error or stale
  NetFtStats stats() const;                         // any thread
  // Any thread: why the sensor is not usable yet (empty when it is) — no record, silence, or a
  // non-zero status word in the newest record.
  std::string not_ready_reason() const;

 private:
  struct Sample {
    Wrench wrench;  // tip frame, SI
    std::uint32_t status = 0;
    std::int64_t received_ns = 0;  // 0: none yet
  };
  void receive_loop();
  void send(RdtCommand command, std::uint32_t count);

  NetFtOptions o_;
  net::UdpSocket socket_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  rt::LatestValue<Sample> latest_;
  StampedWrench measured_;
  bool faulted_ = false, stale_ = false;
  SequenceTracker sequence_;  // receive thread only
  std::atomic<std::uint64_t> received_{0}, malformed_{0}, lost_{0}, reordered_{0}, status_errors_{0},
      stale_trips_{0};
  net::StreamMeter meter_;  // rate and the newest record's time (silence is counted by read())
  std::atomic<std::uint32_t> last_status_{0};
};

}  // namespace vfreg::robot::ati
