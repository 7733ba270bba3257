#include "vfreg/robot/hw/cartesian/stage_client.hpp"

#include <chrono>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::cartesian {

StageClient::StageClient(const StageClientOptions& options) : o_(options), meter_(options.stale_s) {
  const std::string what = "--stage " + o_.address;
  socket_.connect(net::resolve(o_.address, what), what);
  socket_.set_receive_timeout(0.01);
  socket_.set_receive_buffer(1 << 20);
}

StageClient::~StageClient() { stop(); }

void StageClient::start() {
  if (running_.exchange(true)) return;
  rx_ = rt::start_io_thread(o_.io_priority, [this] { receive_loop(); });
  tx_ = rt::start_io_thread(o_.io_priority, [this] { send_loop(); });
}

void StageClient::stop() {
  if (!running_.exchange(false)) return;
  if (rx_.joinable()) rx_.join();
  if (tx_.joinable()) tx_.join();
}

void StageClient::receive_loop() {
  std::uint8_t buf[2048];
  while (running_.load()) {
    bool truncated = false;
    const long n = socket_.receive(buf, sizeof buf, nullptr, &truncated);
    const std::int64_t t = rt::monotonic_ns();
    meter_.tick(t);
    if (n < 0) continue;  // timeout, or the stage's port refused
    const auto fb = truncated ? std::nullopt : decode_feedback(buf, static_cast<std::size_t>(n));
    if (!fb) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    const bool newer = sequence_.accept(fb->sequence);
    lost_.store(sequence_.lost(), std::memory_order_relaxed);
    reordered_.store(sequence_.reordered(), std::memory_order_relaxed);
    if (!newer) continue;
    received_.fetch_add(1, std::memory_order_relaxed);
    meter_.accept(t);
    latest_.write({*fb, t});
    monitor_.write({*fb, t});
  }
}

void StageClient::send_loop() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.command_rate_hz));
  const auto hold_ns = static_cast<std::int64_t>(o_.command_hold_s * 1e9);
  const auto keepalive_ns = static_cast<std::int64_t>(o_.keepalive_s * 1e9);
  auto next = clock::now();
  LoopCommand lc;
  std::int64_t last_written = 0, last_sent_ns = 0, last_hold_ns = 0;
  std::uint32_t sequence = 0;
  while (running_.load()) {
    next += period;
    std::this_thread::sleep_until(next);
    if (clock::now() - next > 10 * period) next = clock::now();
    const std::int64_t now = rt::monotonic_ns();
    if (const StateCommand s = send_state_.exchange(StateCommand{}); s != StateCommand{}) {
      const auto b = encode(s, ++sequence);
      (void)socket_.send(b.data(), b.size());
    }
    // The hold request before the command (a hold() between them is seen next time round).
    std::int64_t hold_at = hold_requested_ns_.load(std::memory_order_acquire);
    command_.read(lc);
    Command c;
    if (hold_at != 0 && lc.written_ns > hold_at &&
        hold_requested_ns_.compare_exchange_strong(hold_at, 0, std::memory_order_acq_rel))
      hold_at = 0;  // control resumed
    const bool holding = hold_at != 0 && lc.written_ns <= hold_at;
    const bool loops = lc.written_ns != 0 && now - lc.written_ns <= hold_ns;
    if (loops && lc.written_ns != last_written) {  // the safe stop's zero velocity goes first
      c = lc.c;
      last_written = lc.written_ns;
    } else if (holding && now - last_hold_ns >= keepalive_ns) {
      c.mode = CommandMode::hold;  // the safe stop: hold, repeated
      last_hold_ns = now;
    } else if (!holding && !loops && now - last_sent_ns >= keepalive_ns) {
      c.mode = CommandMode::hold;  // keep-alive: the stage streams here and holds
    } else {
      continue;
    }
    c.sequence = ++sequence;
    c.time = static_cast<double>(now) * 1e-9;
    const auto b = encode(c);
    if (socket_.send(b.data(), b.size())) {
      sent_.fetch_add(1, std::memory_order_relaxed);
      std::int64_t expected = 0;  // when the first hold was out
      if (holding && c.mode == CommandMode::hold)
        hold_sent_ns_.compare_exchange_strong(expected, rt::monotonic_ns(), std::memory_order_acq_rel);
    } else {
      send_failures_.fetch_add(1, std::memory_order_relaxed);
    }
    last_sent_ns = now;
  }
}

std::string StageClient::not_ready_reason() {
  const Stamped s = monitor_.read();
  const std::string who = "stage (--stage " + o_.address + ")";
  if (s.received_ns == 0) return who + ": no feedback from the stage yet";
  if (rt::monotonic_ns() - s.received_ns > static_cast<std::int64_t>(o_.stale_s * 1e9))
    return who + ": the feedback went quiet";
  if (s.fb.state != OperatingState::enabled) return who + ": not ENABLED";
  if (!s.fb.homed) return who + ": ENABLED but not homed";
  if (!s.fb.position_valid) return who + ": position not valid";
  return {};
}

void StageClient::send_state_command(StateCommand s) { send_state_.store(s); }

StageStats StageClient::stats() const {
  StageStats s;
  s.received = received_.load();
  s.malformed = malformed_.load();
  s.lost = lost_.load();
  s.reordered = reordered_.load();
  s.stale_trips = meter_.stale_trips();
  s.sent = sent_.load();
  s.send_failures = send_failures_.load();
  s.rate_hz = meter_.rate_hz();
  return s;
}

Capabilities StageClient::capabilities() const {
  Capabilities c;
  c.rate_hz = o_.rate_hz;
  c.has_orientation = false;
  c.servo_cp = c.servo_cv = c.servo_cf = true;
  return c;
}

void StageClient::read(double time) {
  (void)time;
  latest_.read(last_);
  fresh_ = last_.received_ns != 0 &&
           rt::monotonic_ns() - last_.received_ns <= static_cast<std::int64_t>(o_.stale_s * 1e9);
  if (!fresh_ || !last_.fb.position_valid) {
    time_ = 0.0;
    return;
  }
  fb_ = last_.fb;
  time_ = fb_.time;
}

JointState StageClient::measured_js() const {
  JointState s;
  s.count = 3;
  s.position.head<3>() = fb_.position;
  s.velocity.head<3>() = fb_.velocity;
  return s;
}

OperatingState StageClient::operating_state() const {
  if (last_.received_ns == 0) return OperatingState::disabled;
  const OperatingState st = last_.fb.state;
  return st == OperatingState::enabled && !last_.fb.homed ? OperatingState::disabled : st;
}

Status StageClient::refuse(Status s) {
  have_command_ = false;  // nothing stale goes out: the next command starts afresh
  pending_ = Command{};
  return s;
}

Status StageClient::servo_cp(const Pose& goal) {
  if (!goal.translation().allFinite()) return refuse(Status::invalid);
  if (operating_state() != OperatingState::enabled) return refuse(Status::not_ready);
  pending_.mode = CommandMode::position;
  pending_.position = goal.translation();
  have_command_ = true;
  return Status::ok;
}

Status StageClient::servo_cv(const Twist& v) {
  if (!v.linear.allFinite()) return refuse(Status::invalid);
  if (operating_state() != OperatingState::enabled) return refuse(Status::not_ready);
  pending_.mode = CommandMode::velocity_force;
  pending_.velocity = v.linear;
  have_command_ = true;
  return Status::ok;
}

Status StageClient::servo_cf(const Wrench& w) {
  if (!w.force.allFinite()) return refuse(Status::invalid);
  if (operating_state() != OperatingState::enabled) return refuse(Status::not_ready);
  pending_.mode = CommandMode::velocity_force;
  pending_.force = w.force;
  have_command_ = true;
  return Status::ok;
}

void StageClient::write(double time) {
  (void)time;
  if (!have_command_) return;
  have_command_ = false;
  command_.write({pending_, rt::monotonic_ns()});
}

Status StageClient::hold() {
  Command zero;  // zero velocity and force first, then the hold mode
  zero.mode = CommandMode::velocity_force;
  pending_ = Command{};
  have_command_ = false;
  const std::int64_t now = rt::monotonic_ns();
  hold_sent_ns_.store(0, std::memory_order_release);
  command_.write({zero, now});
  hold_requested_ns_.store(now, std::memory_order_release);
  return Status::ok;
}

bool StageClient::holding() const {
  const std::int64_t sent = hold_sent_ns_.load(std::memory_order_acquire);
  const auto period = static_cast<std::int64_t>(1e9 / o_.rate_hz);  // feedback a cycle later
  return sent > 0 && last_.received_ns > sent + period && fresh_ && fb_.velocity.norm() < 1e-3;
}

StampedWrench StageClient::Force::measured_cf() const {
  const Stamped& l = s->last_;
  if (!s->fresh_ || !l.fb.force_valid) return {};
  return {Wrench{l.fb.force, Vec3::Zero()}, l.fb.time};
}

}  // namespace vfreg::robot::cartesian
