#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"

#include <cmath>
#include <cstring>

namespace vfreg::robot::cartesian {
namespace {

// Little-endian writes and reads, whatever the host.
struct Writer {
  std::uint8_t* p;
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f64(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    for (int i = 0; i < 8; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void vec(const Vec3& v) {
    for (int i = 0; i < 3; ++i) f64(v[i]);
  }
  void header(MessageType t, std::uint32_t sequence, std::size_t size) {
    u32(kMagic);
    u16(kVersion);
    u16(static_cast<std::uint16_t>(t));
    u32(sequence);
    u32(static_cast<std::uint32_t>(size));
  }
};

struct Reader {
  const std::uint8_t* p;
  std::uint16_t u16() {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v |= static_cast<std::uint16_t>(*p++) << (8 * i);
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
  }
  double f64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  }
  Vec3 vec() {
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = f64();
    return v;
  }
};

std::size_t size_of(MessageType t) {
  switch (t) {
    case MessageType::feedback: return kFeedbackBytes;
    case MessageType::command: return kCommandBytes;
    case MessageType::state_command: return kStateCommandBytes;
  }
  return 0;
}

// Past the header of a datagram of type `t`, or nullopt.
std::optional<Reader> body(const std::uint8_t* data, std::size_t n, MessageType t, std::uint32_t* seq) {
  if (message_type(data, n) != t) return std::nullopt;
  Reader r{data + 8};
  *seq = r.u32();
  r.p += 4;
  return r;
}

}  // namespace

FeedbackBytes encode(const Feedback& f) {
  FeedbackBytes b{};
  Writer w{b.data()};
  w.header(MessageType::feedback, f.sequence, kFeedbackBytes);
  w.f64(f.time);
  w.vec(f.position);
  w.vec(f.velocity);
  w.vec(f.force);
  w.u32(static_cast<std::uint32_t>(f.state));
  w.u32((f.homed ? 1u : 0u) | (f.force_valid ? 2u : 0u) | (f.position_valid ? 4u : 0u));
  return b;
}

CommandBytes encode(const Command& c) {
  CommandBytes b{};
  Writer w{b.data()};
  w.header(MessageType::command, c.sequence, kCommandBytes);
  w.f64(c.time);
  w.u32(static_cast<std::uint32_t>(c.mode));
  w.u32(0);
  w.vec(c.velocity);
  w.vec(c.force);
  w.vec(c.position);
  return b;
}

StateCommandBytes encode(StateCommand s, std::uint32_t sequence) {
  StateCommandBytes b{};
  Writer w{b.data()};
  w.header(MessageType::state_command, sequence, kStateCommandBytes);
  w.u32(static_cast<std::uint32_t>(s));
  w.u32(0);
  return b;
}

std::optional<MessageType> message_type(const std::uint8_t* data, std::size_t n) {
  if (!data || n < kHeaderBytes) return std::nullopt;
  Reader r{data};
  if (r.u32() != kMagic || r.u16() != kVersion) return std::nullopt;
  const std::uint16_t type = r.u16();
  if (type < 1 || type > 3) return std::nullopt;
  const auto t = static_cast<MessageType>(type);
  r.u32();
  if (r.u32() != n || n != size_of(t)) return std::nullopt;
  return t;
}

std::optional<Feedback> decode_feedback(const std::uint8_t* data, std::size_t n) {
  Feedback f;
  auto r = body(data, n, MessageType::feedback, &f.sequence);
  if (!r) return std::nullopt;
  f.time = r->f64();
  f.position = r->vec();
  f.velocity = r->vec();
  f.force = r->vec();
  const std::uint32_t state = r->u32(), flags = r->u32();
  if (state > 3 || (flags & ~7u) || !std::isfinite(f.time) || !f.position.allFinite() ||
      !f.velocity.allFinite() || !f.force.allFinite())
    return std::nullopt;
  f.state = static_cast<OperatingState>(state);
  f.homed = flags & 1u;
  f.force_valid = flags & 2u;
  f.position_valid = flags & 4u;
  return f;
}

std::optional<Command> decode_command(const std::uint8_t* data, std::size_t n) {
  Command c;
  auto r = body(data, n, MessageType::command, &c.sequence);
  if (!r) return std::nullopt;
  c.time = r->f64();
  const std::uint32_t mode = r->u32();
  r->u32();
  c.velocity = r->vec();
  c.force = r->vec();
  c.position = r->vec();
  if (mode > 2 || !std::isfinite(c.time) || !c.velocity.allFinite() || !c.force.allFinite() ||
      !c.position.allFinite())
    return std::nullopt;
  c.mode = static_cast<CommandMode>(mode);
  return c;
}

std::optional<StateCommand> decode_state_command(const std::uint8_t* data, std::size_t n) {
  std::uint32_t seq;
  auto r = body(data, n, MessageType::state_command, &seq);
  if (!r) return std::nullopt;
  const std::uint32_t s = r->u32();
  if (s != 1 && s != 2) return std::nullopt;
  return static_cast<StateCommand>(s);
}

}  // namespace vfreg::robot::cartesian
