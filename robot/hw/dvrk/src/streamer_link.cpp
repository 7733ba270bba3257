#include "vfreg/robot/hw/dvrk/streamer_link.hpp"

#include <algorithm>
#include <chrono>

#include "vfreg/robot/rt/rt_thread.hpp"
#include <cmath>

namespace vfreg::robot::dvrk {
namespace {

bool same_endpoint(const net::Endpoint& a, const net::Endpoint& b) {
  return a.addr.sin_addr.s_addr == b.addr.sin_addr.s_addr && a.addr.sin_port == b.addr.sin_port;
}

std::string encode(const ArmCommand& c) {
  switch (c.kind) {
    case ArmCommand::Kind::servo_jp: return encode_servo_jp(c.a, c.b, c.joints);
    case ArmCommand::Kind::servo_cp: return encode_servo_cp(c.pose);
    case ArmCommand::Kind::servo_jf: return encode_servo_jf(c.a, c.joints);
    case ArmCommand::Kind::servo_ci: return encode_servo_ci(c.impedance);
    case ArmCommand::Kind::none: break;
  }
  return {};
}

}  // namespace

StreamerLink::StreamerLink(const StreamerLinkOptions& options) : o_(options), meter_(options.stale_s) {
  if (!o_.peer_ip.empty())
    peer_ip_ = net::resolve(o_.peer_ip, 0, "--dvrk-peer " + o_.peer_ip).addr.sin_addr.s_addr;
  const std::string what = o_.flag + " " + o_.listen;
  socket_.bind(net::resolve(o_.listen, what), what + " (" + o_.name + ")");
  socket_.set_receive_timeout(0.01);  // the receive thread wakes at least every 10 ms
  socket_.set_receive_buffer(1 << 20);
}

StreamerLink::~StreamerLink() { stop(); }

void StreamerLink::start() {
  if (running_.exchange(true)) return;
  rx_ = rt::start_io_thread(o_.io_priority, [this] { receive_loop(); });
  tx_ = rt::start_io_thread(o_.io_priority, [this] { send_loop(); });
}

void StreamerLink::stop() {
  if (!running_.exchange(false)) return;
  if (rx_.joinable()) rx_.join();
  if (tx_.joinable()) tx_.join();
}

void StreamerLink::receive_loop() {
  // The streamer's datagrams are one command each (well under 1 KiB); 8 KiB takes any sane one,
  // so that an oversized one is seen whole and counted rather than parsed in part.
  static constexpr std::size_t kBuffer = 8192;
  std::string buf(kBuffer, '\0');
  StampedFeedback state;
  double last_js = 0.0;
  net::Endpoint console;  // the latched source
  net::PeriodEstimate period(o_.expected_period_s);
  bool ever_latched = false;
  while (running_.load()) {
    net::Endpoint from;
    bool truncated = false;
    const long n = socket_.receive(buf.data(), buf.size(), &from, &truncated);
    const std::int64_t t = rt::monotonic_ns();
    meter_.tick(t);
    if (n < 0) continue;
    if (relatch_.exchange(false, std::memory_order_acq_rel)) latched_.store(false);
    const bool latched = latched_.load(std::memory_order_relaxed);
    if ((latched && !same_endpoint(from, console)) ||
        (peer_ip_ != 0 && from.addr.sin_addr.s_addr != peer_ip_)) {
      foreign_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (truncated) {
      oversized_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    const std::string_view datagram(buf.data(), static_cast<std::size_t>(n));
    // The console is the first source whose own operating_state says the arm is ready (ENABLED
    // and homed). Taking a new one (after a clear) starts its stream afresh.
    bool latch_now = false;
    if (!latched) {
      ArmFeedback own;
      latch_now = parse_datagram(datagram, own) == Parsed::ok && own.state_known &&
                  own.state == OperatingState::enabled && own.homed;
      if (latch_now && ever_latched) {
        state = StampedFeedback{};
        last_js = 0.0;
        period = net::PeriodEstimate(o_.expected_period_s);
      }
    }
    const JointState js_state_before = state.arm.measured_js;
    const double js_before = state.arm.measured_js_time, cp_before = state.arm.measured_cp_time;
    const Parsed p = parse_datagram(datagram, state.arm);
    if (p == Parsed::malformed) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (p == Parsed::unknown) {
      unknown_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    // The stream's source is where commands go.
    streamer_.write(from);
    streamer_known_.store(true, std::memory_order_release);
    if (latch_now) {
      console = from;
      ever_latched = true;
      latched_.store(true, std::memory_order_release);
    }
    const double js = state.arm.measured_js_time;
    if (js != js_before && js > 0.0) {
      // (A restarted console streams from a new port: foreign until a clear relatches the link,
      // which starts the stream's tracking afresh.)
      if (last_js > 0.0 && js < last_js) {
        reordered_.fetch_add(1, std::memory_order_relaxed);
        state.arm.measured_js = js_state_before;  // keep the newer one
        state.arm.measured_js_time = js_before;
      } else {
        if (last_js > 0.0) {
          lost_.fetch_add(period.step(js - last_js), std::memory_order_relaxed);
          period_s_.store(period.period(), std::memory_order_relaxed);
        }
        last_js = js;
      }
    }
    if (state.arm.measured_js_time != js_before) state.measured_js_ns = t;
    if (state.arm.measured_cp_time != cp_before) state.measured_cp_ns = t;
    received_.fetch_add(1, std::memory_order_relaxed);
    meter_.accept(t);
    state.received_ns = t;
    if (latched || latch_now) feedback_.write(state);  // the loops see the console's data only
    monitor_.write(state);
  }
}

void StreamerLink::hold(const ArmCommand& last) {
  hold_sent_ns_.store(0, std::memory_order_release);
  if (last.kind != ArmCommand::Kind::none) command_.write(last);
  hold_requested_ns_.store(std::max<std::int64_t>(last.written_ns, 1), std::memory_order_release);
}

void StreamerLink::send_loop() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.command_rate_hz));
  const auto hold_ns = static_cast<std::int64_t>(o_.command_hold_s * 1e9);
  const auto repeat_ns = static_cast<std::int64_t>(o_.hold_repeat_s * 1e9);
  const std::string hold_datagram = encode_void("hold");
  auto next = clock::now();
  ArmCommand c;
  net::Endpoint to;
  std::int64_t last_sent = 0, last_hold = 0;
  auto send = [&](const std::string& d) {
    if (d.empty()) {
      encode_failures_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    streamer_.read(to);
    const bool ok = socket_.send_to(d.data(), d.size(), to);
    (ok ? sent_ : send_failures_).fetch_add(1, std::memory_order_relaxed);
    return ok;
  };
  while (running_.load()) {
    next += period;
    std::this_thread::sleep_until(next);
    if (clock::now() - next > 10 * period) next = clock::now();  // after a stall, no burst
    // The hold request before the command: a hold() between the two reads then sees its own
    // last command next time round, never an older command with the new hold.
    std::int64_t hold_at = hold_requested_ns_.load(std::memory_order_acquire);
    command_.read(c);
    const std::int64_t now = rt::monotonic_ns();
    if (hold_at != 0 && c.written_ns > hold_at &&
        hold_requested_ns_.compare_exchange_strong(hold_at, 0, std::memory_order_acq_rel))
      hold_at = 0;  // control resumed (a newer hold() would have changed the request)
    const bool holding = hold_at != 0 && c.written_ns <= hold_at;
    if (!streamer_known_.load(std::memory_order_acquire)) continue;
    const bool fresh = c.kind != ArmCommand::Kind::none && c.written_ns != last_sent &&
                       now - c.written_ns <= hold_ns;
    if (fresh) {  // the hold's own last command goes out before the hold
      send(encode(c));
      last_sent = c.written_ns;
    } else if (holding && now - last_hold >= repeat_ns) {
      if (send(hold_datagram)) {
        holds_sent_.fetch_add(1, std::memory_order_relaxed);
        std::int64_t expected = 0;  // when the first of them was out
        hold_sent_ns_.compare_exchange_strong(expected, rt::monotonic_ns(), std::memory_order_acq_rel);
      }
      last_hold = now;
    }
  }
}

LinkStats StreamerLink::stats() const {
  LinkStats s;
  s.received = received_.load();
  s.malformed = malformed_.load();
  s.unknown = unknown_.load();
  s.oversized = oversized_.load();
  s.lost = lost_.load();
  s.reordered = reordered_.load();
  s.stale_trips = meter_.stale_trips();
  s.sent = sent_.load();
  s.send_failures = send_failures_.load();
  s.encode_failures = encode_failures_.load();
  s.holds_sent = holds_sent_.load();
  s.foreign = foreign_.load();
  s.period_s = period_s_.load();
  s.rate_hz = meter_.rate_hz();
  return s;
}

}  // namespace vfreg::robot::dvrk
