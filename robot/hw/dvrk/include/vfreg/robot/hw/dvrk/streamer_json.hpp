#pragma once
// The sawSocketStreamer's wire format (jhu-saw/sawSocketStreamer, cisst's JSON of the prm types):
// each datagram is a JSON object {"<command>": <payload>}; payloads carry Timestamp, Valid and the
// type's members (prmStateJoint: Name, Position, Velocity, Effort; prmPositionCartesianGet:
// Position {Rotation 3×3, Translation 3}; prmVelocityCartesianGet: VelocityLinear/Angular;
// prmOperatingState: State, IsHomed, IsBusy). Commands go back as one JSON object of at most
// 1023 bytes (the streamer reads into char[1024] and terminates it), with every member cisst's
// DeSerializeTextJSON requires. Not real-time: the link's I/O threads call these.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vfreg/robot/hw/master_arm.hpp"
#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot::dvrk {

constexpr std::size_t kMaxCommandBytes = 1023;

// The latest of each thing one arm's stream carried. A field's time is the console's Timestamp
// (s); 0 until a valid one arrived. A payload with Valid: false clears its field's time.
struct ArmFeedback {
  JointState measured_js;
  double measured_js_time = 0.0;
  Pose measured_cp = Pose::Identity(), setpoint_cp = Pose::Identity();
  double measured_cp_time = 0.0, setpoint_cp_time = 0.0;
  // local/measured_cp: the tip in the arm's own frame, without the console's base frame (the
  // forward kinematics of measured_js with the console's tool), to check vfreg's against.
  Pose local_measured_cp = Pose::Identity();
  double local_measured_cp_time = 0.0;
  Twist measured_cv;
  double measured_cv_time = 0.0;
  bool state_known = false;
  OperatingState state = OperatingState::disabled;
  bool homed = false, busy = false;
  std::string_view state_name() const;  // "ENABLED", ... or "unknown"
};

enum class Parsed : std::uint8_t {
  ok,         // every command in it was read into the feedback
  malformed,  // not JSON, not an object, or a known command whose payload has the wrong shape
  unknown,    // JSON, but no command this client reads (nothing changed)
};

// One datagram (one or more commands) into `fb`. A malformed payload leaves its field as it was.
Parsed parse_datagram(std::string_view datagram, ArmFeedback& fb);

// Commands as the streamer's write commands take them. Each returns the datagram, or an empty
// string when it would pass kMaxCommandBytes or a value is not finite (nothing is sent then).
// servo_jp (prmPositionJointSet): Goal and Velocity, `n` joints each.
std::string encode_servo_jp(const JointVector& goal, const JointVector& velocity, int n);
// servo_cp (prmPositionCartesianSet): Goal, a frame {Rotation (rows), Translation}, in the
// console's frame for the arm (its base frame included).
std::string encode_servo_cp(const Pose& goal);
// servo_jf (prmForceTorqueJointSet): ForceTorque, `n` joints.
std::string encode_servo_jf(const JointVector& effort, int n);
// servo_ci (prmCartesianImpedance): Algorithm 1's spec as the osaCartesianImpedanceController's
// gains — ForceOrientation = R_c, ForcePosition = p_c, P/D/Bias = k/b/a per side; no orientation
// gains. A disabled spec is all-zero gains: zero force.
std::string encode_servo_ci(const ImpedanceSpec& spec);
// A void command (the streamer's "void-commands", e.g. hold): {"<name>":""}.
std::string encode_void(std::string_view name);

}  // namespace vfreg::robot::dvrk
