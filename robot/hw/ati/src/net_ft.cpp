#include "vfreg/robot/hw/ati/net_ft.hpp"

#include <chrono>

namespace vfreg::robot::ati {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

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
  thread_ = std::thread([this] { receive_loop(); });
}

void NetFtSensor::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  send(RdtCommand::stop, 0);
}

void NetFtSensor::bias() { send(RdtCommand::set_bias, 0); }

void NetFtSensor::receive_loop() {
  std::uint8_t buf[1500];
  std::int64_t last_request = now_ns(), window_start = last_request;
  std::uint64_t window_count = 0;
  while (running_.load()) {
    const long n = socket_.receive(buf, sizeof buf);
    const std::int64_t t = now_ns();
    if (t - last_request > static_cast<std::int64_t>(o_.keepalive_s * 1e9)) {
      send(RdtCommand::start_realtime, 0);  // the stream stays alive even if a request was lost
      last_request = t;
    }
    if (t - window_start >= 1'000'000'000) {
      rate_hz_.store(static_cast<double>(window_count) * 1e9 / static_cast<double>(t - window_start));
      window_start = t;
      window_count = 0;
    }
    if (n < 0) continue;  // timeout (or the peer's port is closed: ICMP refused)
    const auto record = decode_record(buf, static_cast<std::size_t>(n));
    if (!record) {
      malformed_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    received_.fetch_add(1, std::memory_order_relaxed);
    ++window_count;
    const bool newer = sequence_.accept(record->rdt_sequence);
    lost_.store(sequence_.lost(), std::memory_order_relaxed);
    reordered_.store(sequence_.reordered(), std::memory_order_relaxed);
    if (!newer) continue;
    if (record->status != 0) status_errors_.fetch_add(1, std::memory_order_relaxed);
    latest_.write({to_tip(to_wrench(*record, o_.calibration), o_.T_sensor_tip), record->status, t});
  }
}

double NetFtSensor::rate_hz() const {
  const double r = rate_hz_.load(std::memory_order_relaxed);
  return r > 0.0 ? r : o_.expected_rate_hz;
}

void NetFtSensor::read(double time) {
  Sample s;
  latest_.read(s);
  const bool silent =
      s.received_ns == 0 || now_ns() - s.received_ns > static_cast<std::int64_t>(o_.stale_s * 1e9);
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
          .rate_hz = rate_hz_.load()};
}

}  // namespace vfreg::robot::ati
