#include "vfreg/robot/hw/dvrk/streamer_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace vfreg::robot::dvrk {
namespace {

using nlohmann::json;

// cisst's vectors: an array of numbers; an empty vector is written as null.
bool read_vector(const json& j, JointVector& out, int* count) {
  if (j.is_null()) {
    *count = 0;
    return true;
  }
  if (!j.is_array() || j.size() > static_cast<std::size_t>(kMaxJoints)) return false;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) return false;
    out[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  *count = static_cast<int>(j.size());
  return true;
}

bool read_vec3(const json& j, Vec3& out) {
  if (!j.is_array() || j.size() != 3) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return false;
    out[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return true;
}

// Common members of every payload: Valid and Timestamp. Returns the time to keep (0: invalid).
bool read_stamp(const json& p, double* time) {
  const auto v = p.find("Valid"), t = p.find("Timestamp");
  if (v == p.end() || !v->is_boolean() || t == p.end() || !t->is_number()) return false;
  *time = v->get<bool>() ? t->get<double>() : 0.0;
  return true;
}

bool read_joint_state(const json& p, ArmFeedback& fb) {
  double time;
  if (!p.is_object() || !read_stamp(p, &time)) return false;
  JointState js;
  int np = 0, nv = 0, ne = 0;
  const auto pos = p.find("Position"), vel = p.find("Velocity"), eff = p.find("Effort");
  if (pos == p.end() || !read_vector(*pos, js.position, &np)) return false;
  if (vel != p.end() && !read_vector(*vel, js.velocity, &nv)) return false;
  if (eff != p.end() && !read_vector(*eff, js.effort, &ne)) return false;
  if ((nv && nv != np) || (ne && ne != np) || !js.position.allFinite()) return false;
  js.count = np;
  fb.measured_js = js;
  fb.measured_js_time = np ? time : 0.0;
  return true;
}

bool read_pose(const json& p, Pose& out, double& out_time) {
  double time;
  if (!p.is_object() || !read_stamp(p, &time)) return false;
  const auto pos = p.find("Position");
  if (pos == p.end() || !pos->is_object()) return false;
  const auto r = pos->find("Rotation"), t = pos->find("Translation");
  if (r == pos->end() || t == pos->end() || !r->is_array() || r->size() != 3) return false;
  Mat3 R;
  Vec3 x, row;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!read_vec3((*r)[i], row)) return false;
    R.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  if (!read_vec3(*t, x)) return false;
  // A rotation, within what %.17g and the console's own orthonormalisation leave.
  if (!((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6)) return false;
  out = Pose::Identity();
  out.linear() = R;
  out.translation() = x;
  out_time = time;
  return true;
}

bool read_twist(const json& p, ArmFeedback& fb) {
  double time;
  if (!p.is_object() || !read_stamp(p, &time)) return false;
  const auto l = p.find("VelocityLinear"), a = p.find("VelocityAngular");
  Twist v;
  if (l == p.end() || !read_vec3(*l, v.linear)) return false;
  if (a != p.end() && !a->is_null() && !read_vec3(*a, v.angular)) return false;
  fb.measured_cv = v;
  fb.measured_cv_time = time;
  return true;
}

bool read_operating_state(const json& p, ArmFeedback& fb) {
  if (!p.is_object()) return false;
  const auto s = p.find("State"), h = p.find("IsHomed"), b = p.find("IsBusy");
  if (s == p.end() || !s->is_string() || h == p.end() || !h->is_boolean()) return false;
  const std::string name = s->get<std::string>();
  OperatingState st;
  if (name == "ENABLED") {
    st = OperatingState::enabled;
  } else if (name == "DISABLED") {
    st = OperatingState::disabled;
  } else if (name == "PAUSED") {
    st = OperatingState::paused;
  } else if (name == "FAULT") {
    st = OperatingState::fault;
  } else {
    return false;
  }
  fb.state = st;
  fb.homed = h->get<bool>();
  fb.busy = b != p.end() && b->is_boolean() && b->get<bool>();
  fb.state_known = true;
  return true;
}

void append_number(std::string& s, double v) {
  char b[32];
  const int n = v == 0.0 ? std::snprintf(b, sizeof b, "0") : std::snprintf(b, sizeof b, "%.9g", v);
  s.append(b, static_cast<std::size_t>(n));
}

void append_array(std::string& s, const double* v, int n) {
  s += '[';
  for (int i = 0; i < n; ++i) {
    if (i) s += ',';
    append_number(s, v[i]);
  }
  s += ']';
}

void append_vec3(std::string& s, const Vec3& v) { append_array(s, v.data(), 3); }

void append_mat3(std::string& s, const Mat3& m) {  // cisst: rows
  s += '[';
  for (int r = 0; r < 3; ++r) {
    if (r) s += ',';
    const Vec3 row = m.row(r).transpose();
    append_vec3(s, row);
  }
  s += ']';
}

// prmCartesianImpedanceHalfPlaneGains: P, D, Bias (Deadband keeps its default, zero). Every
// member has a default, but an empty object reads as missing, so the orientation sides carry P.
void append_gains(std::string& s, const Vec3& p, const Vec3& d, const Vec3& bias) {
  s += "{\"Bias\":";
  append_vec3(s, bias);
  s += ",\"D\":";
  append_vec3(s, d);
  s += ",\"P\":";
  append_vec3(s, p);
  s += '}';
}

std::string finish(std::string s, bool finite) {
  if (!finite || s.size() > kMaxCommandBytes) return {};
  return s;
}

}  // namespace

std::string_view ArmFeedback::state_name() const {
  if (!state_known) return "unknown";
  switch (state) {
    case OperatingState::enabled: return "ENABLED";
    case OperatingState::disabled: return "DISABLED";
    case OperatingState::paused: return "PAUSED";
    case OperatingState::fault: return "FAULT";
  }
  return "unknown";
}

Parsed parse_datagram(std::string_view datagram, ArmFeedback& fb) {
  const json j = json::parse(datagram.begin(), datagram.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.empty()) return Parsed::malformed;
  ArmFeedback next = fb;  // all or nothing
  bool known = false;
  for (const auto& [name, payload] : j.items()) {
    bool ok = true;
    if (name == "measured_js") {
      ok = read_joint_state(payload, next);
    } else if (name == "measured_cp") {
      ok = read_pose(payload, next.measured_cp, next.measured_cp_time);
    } else if (name == "local/measured_cp") {
      ok = read_pose(payload, next.local_measured_cp, next.local_measured_cp_time);
    } else if (name == "setpoint_cp") {
      ok = read_pose(payload, next.setpoint_cp, next.setpoint_cp_time);
    } else if (name == "measured_cv") {
      ok = read_twist(payload, next);
    } else if (name == "operating_state") {
      ok = read_operating_state(payload, next);
    } else {
      continue;
    }
    if (!ok) return Parsed::malformed;
    known = true;
  }
  if (!known) return Parsed::unknown;
  fb = next;
  return Parsed::ok;
}

std::string encode_servo_jp(const JointVector& goal, const JointVector& velocity, int n) {
  if (n < 1 || n > kMaxJoints) return {};
  std::string s = "{\"servo_jp\":{\"Goal\":";
  append_array(s, goal.data(), n);
  s += ",\"Velocity\":";
  append_array(s, velocity.data(), n);
  s += "}}";
  return finish(std::move(s), goal.head(n).allFinite() && velocity.head(n).allFinite());
}

std::string encode_servo_cp(const Pose& goal) {
  std::string s = "{\"servo_cp\":{\"Goal\":{\"Rotation\":";
  append_mat3(s, goal.linear());
  s += ",\"Translation\":";
  append_vec3(s, goal.translation());
  s += "}}}";
  return finish(std::move(s), goal.matrix().allFinite());
}

std::string encode_servo_jf(const JointVector& effort, int n) {
  if (n < 1 || n > kMaxJoints) return {};
  std::string s = "{\"servo_jf\":{\"ForceTorque\":";
  append_array(s, effort.data(), n);
  s += "}}";
  return finish(std::move(s), effort.head(n).allFinite());
}

std::string encode_servo_ci(const ImpedanceSpec& c) {
  ImpedanceSpec z;  // disabled: zero gains at the identity frame
  const ImpedanceSpec& s = c.enabled ? c : z;
  std::string out = "{\"servo_ci\":{\"ForceOrientation\":";
  append_mat3(out, s.R_c);
  out += ",\"ForcePosition\":";
  append_vec3(out, s.p_c);
  out += ",\"OrientationNegative\":{\"P\":[0,0,0]},\"OrientationPositive\":{\"P\":[0,0,0]}";
  out += ",\"PositionNegative\":";
  append_gains(out, s.k_neg, s.b_neg, s.a_neg);
  out += ",\"PositionPositive\":";
  append_gains(out, s.k_pos, s.b_pos, s.a_pos);
  out += ",\"TorqueOrientation\":[[1,0,0],[0,1,0],[0,0,1]]}}";
  const bool finite = s.R_c.allFinite() && s.p_c.allFinite() && s.k_pos.allFinite() &&
                      s.k_neg.allFinite() && s.b_pos.allFinite() && s.b_neg.allFinite() &&
                      s.a_pos.allFinite() && s.a_neg.allFinite();
  return finish(std::move(out), finite);
}

std::string encode_void(std::string_view name) {
  return json{{std::string(name), ""}}.dump();
}

}  // namespace vfreg::robot::dvrk
