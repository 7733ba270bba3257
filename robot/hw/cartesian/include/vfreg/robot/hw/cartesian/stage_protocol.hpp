#pragma once
// vfreg's Cartesian stage protocol, version 1 (docs/stage-protocol.md): fixed-size little-endian
// datagrams over UDP, each with a 16-byte header {u32 magic "VFST", u16 version, u16 type,
// u32 sequence, u32 size}. Feedback goes up (position, velocity, the tip's force, state),
// motion/force commands and state commands go down. Encoding and decoding are RT-safe (fixed
// buffers, no allocation); decoding rejects a wrong magic, version, type, size or a non-finite value.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot::cartesian {

constexpr std::uint32_t kMagic = 0x54534656;  // "VFST" as little-endian bytes
constexpr std::uint16_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 16, kFeedbackBytes = 104, kCommandBytes = 104,
                      kStateCommandBytes = 24;

enum class MessageType : std::uint16_t { feedback = 1, command = 2, state_command = 3 };

struct Feedback {
  std::uint32_t sequence = 0;
  double time = 0.0;           // s, the stage's clock
  Vec3 position = Vec3::Zero();  // m, stage base frame
  Vec3 velocity = Vec3::Zero();  // m/s
  Vec3 force = Vec3::Zero();     // N: the environment on the probe, base frame
  OperatingState state = OperatingState::disabled;
  bool homed = false, force_valid = false, position_valid = false;
};

enum class CommandMode : std::uint32_t {
  hold = 0,            // stay where it is (also the keep-alive before control starts)
  velocity_force = 1,  // servo_cv on the motion axes plus servo_cf along the force's direction
  position = 2,        // servo_cp
};

struct Command {
  std::uint32_t sequence = 0;
  double time = 0.0;  // s, the sender's clock
  CommandMode mode = CommandMode::hold;
  Vec3 velocity = Vec3::Zero(), force = Vec3::Zero(), position = Vec3::Zero();
};

enum class StateCommand : std::uint32_t { enable = 1, disable = 2 };

using FeedbackBytes = std::array<std::uint8_t, kFeedbackBytes>;
using CommandBytes = std::array<std::uint8_t, kCommandBytes>;
using StateCommandBytes = std::array<std::uint8_t, kStateCommandBytes>;

FeedbackBytes encode(const Feedback& f);
CommandBytes encode(const Command& c);
StateCommandBytes encode(StateCommand s, std::uint32_t sequence);

// The datagram's type, when its header is this protocol's (magic, version, size as the type's).
std::optional<MessageType> message_type(const std::uint8_t* data, std::size_t n);
std::optional<Feedback> decode_feedback(const std::uint8_t* data, std::size_t n);
std::optional<Command> decode_command(const std::uint8_t* data, std::size_t n);
std::optional<StateCommand> decode_state_command(const std::uint8_t* data, std::size_t n);

}  // namespace vfreg::robot::cartesian
