#include "stage_server.hpp"

#include <chrono>

#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::app {

StageServer::StageServer(StageServerOptions options)
    : o_(std::move(options)), sensor_(FtSensorOptions::nano17()) {
  socket_.bind(net::resolve(o_.listen, "--listen " + o_.listen), "--listen");
  if (o_.tissue_m.face_count() > 0) tissue_ = std::make_unique<PhantomContact>(o_.tissue_m, o_.contact);
  if (!o_.enabled) stage_.disable();
}

StageServer::~StageServer() { stop(); }

void StageServer::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { loop(); });
}

void StageServer::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

StageServerStats StageServer::stats() const {
  return {commands_.load(), state_commands_.load(), malformed_.load(), sent_.load(), timeouts_.load()};
}

Vec3 StageServer::position() const { return {x_.load(), y_.load(), z_.load()}; }

double StageServer::idle_s() const {
  const std::int64_t last = last_datagram_ns_.load();
  return last == 0 ? -1.0 : static_cast<double>(rt::monotonic_ns() - last) * 1e-9;
}

void StageServer::loop() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.rate_hz));
  const auto t0 = clock::now();
  auto next = t0;
  net::Endpoint client;
  cartesian::Command command;
  double last_command_t = -1.0;
  bool holding = true;
  std::uint32_t sequence = 0;
  std::uint8_t buf[2048];
  while (running_.load()) {
    next += period;
    std::this_thread::sleep_until(next);
    if (clock::now() - next > 50 * period) next = clock::now();
    const double t = std::chrono::duration<double>(clock::now() - t0).count();
    // Everything that came since the last cycle: the newest command wins.
    net::Endpoint from;
    bool truncated = false;
    long n;
    while ((n = socket_.try_receive(buf, sizeof buf, &from, &truncated)) >= 0) {
      last_datagram_ns_.store(rt::monotonic_ns(), std::memory_order_relaxed);
      const auto type = truncated ? std::nullopt : cartesian::message_type(buf, static_cast<std::size_t>(n));
      if (type == cartesian::MessageType::command) {
        if (const auto c = cartesian::decode_command(buf, static_cast<std::size_t>(n))) {
          command = *c;
          last_command_t = t;
          client = from;
          commands_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
      } else if (type == cartesian::MessageType::state_command) {
        if (const auto s = cartesian::decode_state_command(buf, static_cast<std::size_t>(n))) {
          s == cartesian::StateCommand::enable ? stage_.enable() : stage_.disable();
          client = from;
          state_commands_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
      }
      malformed_.fetch_add(1, std::memory_order_relaxed);
    }
    const bool timed_out = last_command_t < 0.0 || t - last_command_t > o_.command_timeout_s;
    if (timed_out && !holding && last_command_t >= 0.0) timeouts_.fetch_add(1, std::memory_order_relaxed);
    holding = timed_out || command.mode == cartesian::CommandMode::hold;
    if (holding) {
      stage_.servo_cv(Twist{});
      stage_.servo_cf(Wrench{});
    } else if (command.mode == cartesian::CommandMode::position) {
      stage_.servo_cp(position_pose(command.position));
    } else {
      stage_.servo_cv(linear_twist(command.velocity));
      Wrench w;
      w.force = command.force;
      stage_.servo_cf(w);
    }
    // The plant: the tissue's force on the probe, the sensor, one LLC period.
    const ContactState contact =
        tissue_ ? tissue_->contact(stage_.position(), stage_.velocity()) : ContactState{};
    stage_.apply_tip_force(contact.wrench.force);
    sensor_.set_true_wrench(contact.wrench);
    sensor_.read(t);
    stage_.read(t);
    stage_.step();
    const Vec3 p = stage_.measured_cp().translation();
    x_.store(p.x()), y_.store(p.y()), z_.store(p.z());
    if (!client.valid() || (o_.silent_after_s > 0.0 && t > o_.silent_after_s)) continue;
    cartesian::Feedback f;
    f.sequence = ++sequence;
    f.time = t;
    f.position = p;
    f.velocity = stage_.measured_cv().linear;
    f.force = sensor_.measured_cf().wrench.force;
    f.state = stage_.operating_state();
    f.homed = o_.homed;
    f.force_valid = sensor_.measured_cf().time > 0.0;
    f.position_valid = true;
    const auto b = cartesian::encode(f);
    if (socket_.send_to(b.data(), b.size(), client)) sent_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace vfreg::robot::app
