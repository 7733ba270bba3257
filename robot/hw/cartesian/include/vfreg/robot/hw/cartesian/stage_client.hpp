#pragma once
// A Cartesian stage behind vfreg's stage protocol (stage_protocol.hpp), as vfreg's SlaveArm, with
// the stage's own tip force as a ForceSensor (force()). Like the dVRK link: a receive thread
// parses feedback into a latest-value buffer and counts malformed, lost and reordered datagrams
// (sequence numbers) and silences; a send thread sends the loops' latest command at up to
// command_rate_hz, and a hold every keepalive_s while the loops send nothing (which also makes
// the stage stream to this client). The control calls are RT-safe: no socket, no lock.

#include <atomic>
#include <string>
#include <thread>

#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"
#include "vfreg/robot/hw/force_sensor.hpp"
#include "vfreg/robot/hw/net/sequence.hpp"
#include "vfreg/robot/hw/net/stream_meter.hpp"
#include "vfreg/robot/hw/net/udp.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"
#include "vfreg/robot/rt/latest_value.hpp"

namespace vfreg::robot::cartesian {

struct StageClientOptions {
  std::string address = "127.0.0.1:47300";  // the stage's HOST:PORT
  double stale_s = 0.05;
  double command_rate_hz = 1000.0;
  double keepalive_s = 0.02;
  double command_hold_s = 0.1;  // a loop command older than this is not sent
  double rate_hz = 1000.0;      // the stage's LLC
  int io_priority = 0;  // SCHED_FIFO priority of its I/O threads; 0: normal scheduling
};

struct StageStats {
  std::uint64_t received = 0, malformed = 0, lost = 0, reordered = 0, stale_trips = 0, sent = 0,
                send_failures = 0;
  double rate_hz = 0.0;
};

class StageClient final : public SlaveArm {
 public:
  // Throws std::runtime_error naming --stage and the address.
  explicit StageClient(const StageClientOptions& options);
  ~StageClient() override;
  StageClient(const StageClient&) = delete;
  StageClient& operator=(const StageClient&) = delete;

  void start();                    // not RT
  void stop();                     // not RT
  std::string not_ready_reason();  // not RT, one thread beside the loops; empty when ready
  void send_state_command(StateCommand s);  // not RT
  StageStats stats() const;        // any thread
  ForceSensor& force() { return force_; }

  Capabilities capabilities() const override;
  void read(double time) override;
  Pose measured_cp() const override { return position_pose(fb_.position); }
  Twist measured_cv() const override { return linear_twist(fb_.velocity); }
  JointState measured_js() const override;
  OperatingState operating_state() const override;
  double measured_time() const override { return time_; }  // the stage's; 0: stale
  void enable() override { send_state_ = StateCommand::enable; }
  void disable() override { send_state_ = StateCommand::disable; }
  Status servo_cp(const Pose& goal) override;
  Status servo_cv(const Twist& velocity) override;
  Status servo_cf(const Wrench& wrench) override;
  void write(double time) override;  // sends what a servo_* accepted since the last write
  // Zero velocity and force, then the stage's hold mode; confirmed once feedback that arrived
  // after the hold shows it still.
  Status hold() override;
  bool holding() const override;

 private:
  struct Stamped {
    Feedback fb;
    std::int64_t received_ns = 0;
  };
  struct LoopCommand {
    Command c;
    std::int64_t written_ns = 0;
  };
  // The stage's force sensor, read with the arm (read() of the arm samples both).
  struct Force final : ForceSensor {
    StageClient* s;
    explicit Force(StageClient* s) : s(s) {}
    double rate_hz() const override { return s->o_.rate_hz; }
    void read(double time) override { (void)time; }
    StampedWrench measured_cf() const override;
  };
  void receive_loop();
  void send_loop();
  Status refuse(Status s);

  StageClientOptions o_;
  net::UdpSocket socket_;
  std::thread rx_, tx_;
  std::atomic<bool> running_{false};
  rt::LatestValue<Stamped> latest_, monitor_;  // the loops' feedback; not_ready_reason's copy
  rt::LatestValue<LoopCommand> command_;
  // The loops' side.
  Stamped last_;
  Feedback fb_;
  double time_ = 0.0;
  bool fresh_ = false;
  Command pending_;
  bool have_command_ = false;  // a servo_* accepted since the last write; a refusal clears it
  std::atomic<std::int64_t> hold_requested_ns_{0}, hold_sent_ns_{0};
  std::atomic<StateCommand> send_state_{StateCommand{}};
  Force force_{this};
  net::SequenceTracker sequence_;  // receive thread
  net::StreamMeter meter_;
  std::atomic<std::uint64_t> received_{0}, malformed_{0}, lost_{0}, reordered_{0}, sent_{0},
      send_failures_{0};
};

}  // namespace vfreg::robot::cartesian
