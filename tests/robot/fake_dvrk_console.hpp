#pragma once
// A fake dVRK console for loopback tests: one sawSocketStreamer per arm, as jhu-saw's
// mtsSocketStreamer behaves. Each period it sends one datagram per read command, in sorted name
// order, {"<command>":<payload>} plus a newline, compact, sorted keys (jsoncpp's FastWriter of
// cisst's SerializeTextJSON), from its own ephemeral port to the client's configured port; then it
// drains every datagram that arrived and runs the commands the way cisst's DeSerializeTextJSON
// takes them (every member without a default present and non-empty; sizes checked by the arm),
// dropping a command that fails to parse. The arm behind it is kinematic: a PSM whose joints
// move toward each accepted servo_jp goal at a bounded rate, or an MTM held still by a hand,
// which records each accepted servo_ci. Faults to order: silence, Valid false, any state,
// not homed, garbage datagrams.

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <vector>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "vfreg/robot/control/mtm_kinematics.hpp"
#include "vfreg/robot/control/psm_kinematics.hpp"
#include "robot/loopback.hpp"
#include "vfreg/robot/hw/net/udp.hpp"

namespace vfreg::testing {

class FakeStreamer {
 public:
  enum class Arm { psm, mtm };
  FakeStreamer(Arm arm, int client_port, double period_s = 0.002)
      : arm_(arm), period_(period_s), kin_(robot::PsmKinematics::large_needle_driver()) {
    socket_.bind(robot::net::resolve("127.0.0.1", 0, "fake streamer"), "fake streamer");
    socket_.set_receive_buffer(1 << 20);
    client_ = robot::net::resolve("127.0.0.1", client_port, "fake streamer");
    q_ << 0.0, 0.0, 0.12, 0.0, 0.0, 0.0;
    goal_ = q_;
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeStreamer() {
    run_ = false;
    thread_.join();
  }

  // Faults and state, settable from the test.
  std::atomic<bool> silent{false}, invalid{false}, homed{true};
  void set_state(const std::string& s) {
    std::lock_guard<std::mutex> l(m_);
    state_ = s;
  }
  void send_raw(const std::string& datagram) {
    std::lock_guard<std::mutex> l(m_);
    raw_.push_back(datagram);
  }
  // What arrived.
  std::atomic<int> accepted{0}, rejected{0}, unknown_commands{0}, voids{0};
  std::atomic<int> nonzero_impedance{0};  // servo_ci with a stiffness that is not zero
  std::string last_error() {
    std::lock_guard<std::mutex> l(m_);
    return last_error_;
  }
  nlohmann::json last_command() {  // the last accepted command's payload
    std::lock_guard<std::mutex> l(m_);
    return last_payload_;
  }
  std::string last_command_name() {  // the last accepted command ("hold", "servo_jp", ...)
    std::lock_guard<std::mutex> l(m_);
    return last_name_;
  }
  nlohmann::json last_command(const std::string& name) {  // the last accepted `name`'s payload
    std::lock_guard<std::mutex> l(m_);
    const auto it = last_by_name_.find(name);
    return it == last_by_name_.end() ? nlohmann::json() : it->second;
  }
  // The names of the accepted commands in order (the last 64).
  std::vector<std::string> recent_commands() {
    std::lock_guard<std::mutex> l(m_);
    return {recent_.begin(), recent_.end()};
  }
  robot::Vec6 q() {
    std::lock_guard<std::mutex> l(m_);
    return q_;
  }
  void set_joints(const robot::Vec6& q) {  // where the arm is, and stays
    std::lock_guard<std::mutex> l(m_);
    q_ = goal_ = q;
  }
  robot::Pose measured_cp() {
    std::lock_guard<std::mutex> l(m_);
    return kin_.forward(q_);
  }
  int port() const { return socket_.local().port(); }
  double max_joint_rate = 0.5;  // rad/s (m/s for insertion) toward the goal
  // Where the console's tool definition puts the tip beyond the large needle driver's (x, m):
  // another instrument mounted than vfreg was told.
  std::atomic<double> tool_offset_m{0.0};

 private:
  using json = nlohmann::json;
  static json vec(const double* v, int n) {
    json a = json::array();
    for (int i = 0; i < n; ++i) a.push_back(v[i]);
    return a;
  }
  static json pose_json(const robot::Pose& T, double t, bool valid, const char* moving,
                        const char* reference) {
    json rot = json::array();
    for (int r = 0; r < 3; ++r) {
      const robot::Vec3 row = T.linear().row(r).transpose();
      rot.push_back(vec(row.data(), 3));
    }
    const robot::Vec3 x = T.translation();
    return {{"AutomaticTimestamp", false}, {"MovingFrame", moving}, {"ReferenceFrame", reference},
            {"Position", {{"Rotation", rot}, {"Translation", vec(x.data(), 3)}}},
            {"Timestamp", t}, {"Valid", valid}};
  }
  void put(const json& j) {
    const std::string s = j.dump() + "\n";  // nlohmann's objects keep sorted keys, as jsoncpp's
    (void)socket_.send_to(s.data(), s.size(), client_);
  }
  void send_state(double t) {
    std::lock_guard<std::mutex> l(m_);
    const bool valid = !invalid;
    const char* name = arm_ == Arm::psm ? "PSM1" : "MTMR";
    const robot::Pose T = arm_ == Arm::psm ? kin_.forward(q_) : mtm_kin_.forward(mtm_q_);
    put({{"measured_cp", pose_json(T, t, valid, name, arm_ == Arm::psm ? "PSM1_base" : "MTMR_base")}});
    put({{"measured_cv",
          {{"AutomaticTimestamp", false}, {"MovingFrame", name}, {"ReferenceFrame", "base"},
           {"Timestamp", t}, {"Valid", valid}, {"VelocityAngular", {0, 0, 0}},
           {"VelocityLinear", vec(v_lin_.data(), 3)}}}});
    if (arm_ == Arm::psm) {
      json names = {"yaw", "pitch", "insertion", "roll", "wrist_pitch", "wrist_yaw"};
      put({{"measured_js",
            {{"AutomaticTimestamp", false}, {"Effort", vec(robot::Vec6::Zero().eval().data(), 6)},
             {"Name", names}, {"Position", vec(q_.data(), 6)}, {"Timestamp", t}, {"Valid", valid},
             {"Velocity", vec(qd_.data(), 6)}}}});
    } else {
      json names = {"outer_yaw", "shoulder_pitch", "elbow_pitch", "wrist_platform", "wrist_pitch",
                    "wrist_yaw", "wrist_roll"};
      const robot::Vec7 zero = robot::Vec7::Zero();
      put({{"measured_js",
            {{"AutomaticTimestamp", false}, {"Effort", vec(zero.data(), 7)}, {"Name", names},
             {"Position", vec(mtm_q_.data(), 7)}, {"Timestamp", t}, {"Valid", valid},
             {"Velocity", vec(zero.data(), 7)}}}});
    }
    put({{"operating_state",
          {{"AutomaticTimestamp", true}, {"IsBusy", false}, {"IsHomed", homed.load()},
           {"State", state_}, {"SubState", ""}, {"Timestamp", t}, {"Valid", true}}}});
    if (arm_ == Arm::psm) {
      put({{"setpoint_cp", pose_json(kin_.forward(goal_), t, valid, name, "PSM1_base")}});
      robot::Pose local = kin_.forward(q_);  // the console's own tool: the large needle driver
      local.translation() += robot::Vec3(tool_offset_m.load(), 0.0, 0.0);
      put({{"local/measured_cp", pose_json(local, t, valid, name, "PSM1_base")}});
    }
  }
  void send_queued() {  // what the test asked to send, even while the arm's stream is silent
    std::lock_guard<std::mutex> l(m_);
    for (const std::string& r : raw_) (void)socket_.send_to(r.data(), r.size(), client_);
    raw_.clear();
  }
  // cisst: a member without a default must be present and non-empty (Json::Value::empty()).
  static bool present(const json& p, const char* k) {
    const auto it = p.find(k);
    return it != p.end() && !it->is_null() && !(it->is_array() && it->empty()) &&
           !(it->is_object() && it->empty());
  }
  static bool numbers(const json& a, std::size_t n) {
    if (!a.is_array() || a.size() != n) return false;
    for (const json& x : a)
      if (!x.is_number()) return false;
    return true;
  }
  static bool mat3(const json& a) {
    if (!a.is_array() || a.size() != 3) return false;
    for (const json& r : a)
      if (!numbers(r, 3)) return false;
    return true;
  }
  static bool gains(const json& g) {
    if (!g.is_object() || g.empty()) return false;
    for (const char* k : {"P", "D", "Bias", "Deadband"})
      if (g.contains(k) && !numbers(g[k], 3)) return false;
    return true;
  }
  // Returns "" when the command was accepted.
  std::string run_command(const std::string& name, const json& p) {
    const std::string err = validate(arm_, name, p);
    if (!err.empty()) {
      if (err.rfind("command \"", 0) == 0) ++unknown_commands;
      return err;
    }
    if (name == "hold") {
      ++voids;
      goal_ = q_;
    } else if (name == "servo_ci") {
      for (const char* side : {"PositionPositive", "PositionNegative"})
        for (const auto& k : p[side]["P"])
          if (k.get<double>() != 0.0) {
            ++nonzero_impedance;
            return {};
          }
    } else if (name == "servo_jp") {
      for (int i = 0; i < 6; ++i) goal_[i] = p["Goal"][static_cast<std::size_t>(i)].get<double>();
    }
    return {};
  }

 public:
  // What the console's DeSerializeTextJSON and the arm make of one command ("" when accepted).
  static std::string validate(Arm arm, const std::string& name, const json& p) {
    if (name == "hold") return {};
    if (arm == Arm::psm && name == "servo_jp") {
      if (!p.is_object() || !present(p, "Goal")) return "servo_jp: empty JSON value for: mGoal";
      if (!numbers(p["Goal"], 6)) return "servo_jp: Goal size or type";
      if (p.contains("Velocity") && !p["Velocity"].is_null() && !numbers(p["Velocity"], 6))
        return "servo_jp: Velocity size or type";
      return {};
    }
    if (arm == Arm::psm && name == "servo_cp") {
      if (!p.is_object() || !present(p, "Goal")) return "servo_cp: empty JSON value for: mGoal";
      const json& g = p["Goal"];
      if (!g.is_object() || !g.contains("Rotation") || !mat3(g["Rotation"]) || !g.contains("Translation") ||
          !numbers(g["Translation"], 3))
        return "servo_cp: Goal is no frame";
      return {};
    }
    if (arm == Arm::mtm && name == "servo_jf") {
      if (!p.is_object() || !present(p, "ForceTorque")) return "servo_jf: empty JSON value for: mForceTorque";
      if (!numbers(p["ForceTorque"], 7)) return "servo_jf: ForceTorque size or type";
      return {};
    }
    if (arm == Arm::mtm && name == "servo_ci") {
      if (!p.is_object()) return "servo_ci: not an object";
      for (const char* k : {"ForceOrientation", "ForcePosition", "TorqueOrientation", "PositionPositive",
                            "PositionNegative", "OrientationPositive", "OrientationNegative"})
        if (!present(p, k)) return std::string("servo_ci: empty JSON value for: ") + k;
      if (!mat3(p["ForceOrientation"]) || !mat3(p["TorqueOrientation"]) || !numbers(p["ForcePosition"], 3))
        return "servo_ci: frame sizes";
      for (const char* k : {"PositionPositive", "PositionNegative", "OrientationPositive", "OrientationNegative"})
        if (!gains(p[k])) return std::string("servo_ci: gains ") + k;
      return {};
    }
    return "command \"" + name + "\" not found";
  }

 private:
  void drain() {
    char buf[1024];  // as the streamer: char[1024], the datagram terminated after what it read
    long n;
    robot::net::Endpoint from;
    while ((n = socket_.try_receive(buf, sizeof buf - 1, &from)) > 0) {
      buf[n] = 0;
      const json j = json::parse(buf, nullptr, false);
      std::lock_guard<std::mutex> l(m_);
      if (j.is_discarded() || !j.is_object()) {
        ++rejected;
        last_error_ = "failed to parse buffer";
        continue;
      }
      for (const auto& [name, payload] : j.items()) {  // sorted key order, as jsoncpp iterates
        const std::string err = run_command(name, payload);
        if (err.empty()) {
          ++accepted;
          last_payload_ = payload;
          last_name_ = name;
          last_by_name_[name] = payload;
          recent_.push_back(name);
          if (recent_.size() > 64) recent_.pop_front();
        } else {
          ++rejected;
          last_error_ = err;
        }
      }
    }
  }
  void step() {
    std::lock_guard<std::mutex> l(m_);
    const robot::Vec6 before = q_;
    for (int i = 0; i < 6; ++i) {
      const double step = max_joint_rate * period_;
      q_[i] += std::clamp(goal_[i] - q_[i], -step, step);
    }
    qd_ = (q_ - before) / period_;
    const robot::Vec3 p0 = kin_.forward(before).translation(), p1 = kin_.forward(q_).translation();
    v_lin_ = (p1 - p0) / period_;
  }
  void loop() {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto next = t0;
    while (run_) {
      next += std::chrono::nanoseconds(static_cast<long long>(period_ * 1e9));
      std::this_thread::sleep_until(next);
      step();
      const double t = std::chrono::duration<double>(clock::now() - t0).count() + 100.0;
      if (!silent) send_state(t);
      send_queued();
      drain();
    }
  }

  Arm arm_;
  double period_;
  robot::PsmKinematics kin_;
  robot::MtmKinematics mtm_kin_ = robot::MtmKinematics::mtm_right();

 public:
  // The MTM's joints: a hand holding the handle still, in the middle of the workspace.
  robot::Vec7 mtm_q_ = (robot::Vec7() << -0.2, 0.3, -0.1, 0.8, 0.4, 0.1, 0.5).finished();

 private:
  robot::net::UdpSocket socket_;
  robot::net::Endpoint client_;
  std::mutex m_;
  std::string state_ = "ENABLED", last_error_;
  std::vector<std::string> raw_;
  json last_payload_;
  std::string last_name_;
  std::map<std::string, json> last_by_name_;
  std::deque<std::string> recent_;
  robot::Vec6 q_, qd_ = robot::Vec6::Zero(), goal_;
  robot::Vec3 v_lin_ = robot::Vec3::Zero();
  std::atomic<bool> run_{true};
  std::thread thread_;
};

}  // namespace vfreg::testing
