#pragma once
// vfreg-stage-sim's core: the simulated Cartesian stage (mass, friction, its LLC of Fig. 5), the
// tissue it touches and its tip F/T sensor, run at 1 kHz behind vfreg's stage protocol
// (docs/stage-protocol.md) on a UDP port — a stand-in for the paper's Simulink Real-Time target,
// so the cartesian backend runs over a real socket. It streams feedback to whoever sent it the
// last datagram, applies the latest command, holds when commands stop for command_timeout_s, and
// drops (and counts) datagrams that are not the protocol's. A simulator, not vfreg's loops: it
// does its socket I/O in its own cycle.

#include <atomic>
#include <string>
#include <thread>

#include "vfreg/geometry/mesh.hpp"
#include "vfreg/robot/hw/net/udp.hpp"
#include "vfreg/robot/sim/contact.hpp"
#include "vfreg/robot/sim/ft_sensor_sim.hpp"
#include "vfreg/robot/sim/stage_sim.hpp"

namespace vfreg::robot::app {

struct StageServerOptions {
  std::string listen = "127.0.0.1:47300";  // port 0: an ephemeral one (see address())
  geometry::TriangleMesh tissue_m;         // in the stage's frame, m; no faces: free space
  ContactOptions contact;
  double rate_hz = 1000.0;
  double command_timeout_s = 0.05;  // no command this long: hold
  double silent_after_s = 0.0;      // > 0: stop sending feedback after this long (tests)
  bool enabled = true, homed = true;
};

struct StageServerStats {
  std::uint64_t commands = 0, state_commands = 0, malformed = 0, feedback_sent = 0, timeouts = 0;
};

class StageServer {
 public:
  explicit StageServer(StageServerOptions options);  // binds; throws std::runtime_error
  ~StageServer();
  void start();
  void stop();
  net::Endpoint address() const { return socket_.local(); }
  StageServerStats stats() const;
  Vec3 position() const;  // any thread (approximately: the last cycle's)
  // Seconds since the last datagram from a client; negative before the first.
  double idle_s() const;

 private:
  void loop();
  StageServerOptions o_;
  net::UdpSocket socket_;
  SimStage stage_;
  SimForceSensor sensor_;
  std::unique_ptr<PhantomContact> tissue_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> commands_{0}, state_commands_{0}, malformed_{0}, sent_{0}, timeouts_{0};
  std::atomic<double> x_{0.0}, y_{0.0}, z_{0.0};
  std::atomic<std::int64_t> last_datagram_ns_{0};
};

}  // namespace vfreg::robot::app
