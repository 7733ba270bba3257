#include "vfreg/robot/hw/ati/net_ft.hpp"

#include <algorithm>
#include <cstdio>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::ati {

NetFtSensor::NetFtSensor(const NetFtOptions& options) : o_(options) {
  const std::string what = "--ati " + o_.host + ":" + std::to_string(o_.port);
  socket_.connect(net::resolve(o_.host, o_.port, what), what);
  socket_.set_receive_timeout(0.02);  // the receive thread wakes at least every 20 ms to see stop()
  socket_.set_receive_buffer(1 << 20);  // ~1 s of records at 7 kHz, should the thread be held up
}

NetFtSensor::~NetFtSensor() { stop(); }

void NetFtSensor::send(RdtCommand command, std::uint32_t count) {
  const auto b = encode_request(command, count);
  (void)socket_.send(b.data(), b.size());
}

void NetFtSensor::start() {
  if (running_.exchange(true)) return;
  if (o_.bias_at_start) send(RdtCommand::set_bias, 0);
  send(RdtCommand::start_realtime, 0);
  thread_ = rt::start_io_thread(o_.io_priority, [this] { receive_loop(); });
}

void NetFtSensor::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  send(RdtCommand::stop, 0);
}

void NetFtSensor::bias() { send(RdtCommand::set_bias, 0); }

void NetFtSensor::receive_loop() {
  std::uint8_t buf[1500];
  std::int64_t last_request = rt::monotonic_ns();
  while (running_.load()) {
    const long n = socket_.receive(buf, sizeof buf);
    const std::int64_t t = rt::monotonic_ns();
    // A stream that went quiet gets its start request again (the first may have been lost).
    // Each start makes the sensor count rdt_sequence from 1 again (the manual, section 10), so
    // the tracking starts again with it.
    const std::int64_t heard = meter_.last_ns();
    const auto keepalive = static_cast<std::int64_t>(o_.keepalive_s * 1e9);
    if (t - std::max(heard, last_request) > keepalive) {
      send(RdtCommand::start_realtime, 0);
      sequence_.restart();
      last_request = t;
    }
    meter_.tick(t);
    if (n < 0) continue;  // timeout (or the peer's port is closed: ICMP refused)
    const auto record = decode_record(buf, static_cast<std::size_t>(n));
    if (!record) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    received_.fetch_add(1, std::memory_order_relaxed);
    meter_.accept(t);
    const bool newer = sequence_.accept(record->rdt_sequence);
    lost_.store(sequence_.lost(), std::memory_order_relaxed);
    reordered_.store(sequence_.reordered(), std::memory_order_relaxed);
    if (!newer) continue;
    if (record->status != 0) status_errors_.fetch_add(1, std::memory_order_relaxed);
    last_status_.store(record->status, std::memory_order_relaxed);
    latest_.write({to_tip(to_wrench(*record, o_.calibration), o_.T_sensor_tip), record->status, t});
  }
}

double NetFtSensor::rate_hz() const {
  const double r = meter_.rate_hz();
  return r > 0.0 ? r : o_.expected_rate_hz;
}

void NetFtSensor::read(double time) {
  Sample s;
  latest_.read(s);
  const bool silent =
      s.received_ns == 0 || rt::monotonic_ns() - s.received_ns > static_cast<std::int64_t>(o_.stale_s * 1e9);
  if (silent && !stale_ && s.received_ns != 0) stale_trips_.fetch_add(1, std::memory_order_relaxed);
  stale_ = silent;
  faulted_ = silent || s.status != 0;
  measured_.wrench = s.wrench;
  measured_.time = faulted_ ? 0.0 : time;
}

NetFtStats NetFtSensor::stats() const {
  return {.received = received_.load(),
          .malformed = malformed_.load(),
          .lost = lost_.load(),
          .reordered = reordered_.load(),
          .status_errors = status_errors_.load(),
          .stale_trips = stale_trips_.load(),
          .rate_hz = meter_.rate_hz()};
}

}  // namespace vfreg::robot::ati

namespace vfreg::robot::ati {

std::string NetFtSensor::not_ready_reason() const {
  const std::string who = "Net F/T (--ati " + o_.host + ":" + std::to_string(o_.port) + ")";
  const std::int64_t last = meter_.last_ns();
  if (last == 0) return who + ": no records yet";
  if (rt::monotonic_ns() - last > static_cast<std::int64_t>(o_.stale_s * 1e9))
    return who + ": the stream went quiet";
  if (const std::uint32_t s = last_status_.load(std::memory_order_relaxed)) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", s);
    return who + ": status word " + hex;
  }
  return {};
}

}  // namespace vfreg::robot::ati
