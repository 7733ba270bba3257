#include "vfreg/robot/teleop/teleop.hpp"

#include <algorithm>
#include <cmath>

namespace vfreg::robot {

const char* to_string(Behavior b) {
  switch (b) {
    case Behavior::hold:
      return "hold";
    case Behavior::follow:
      return "follow";
    case Behavior::vf:
      return "vf";
    case Behavior::scan:
      return "scan";
    case Behavior::safe:
      return "safe";
  }
  return "unknown";
}

void TeleOp::enter(Behavior b, const TeleOpInput& in) {
  behavior_ = b;
  switched_t_ = in.t;
  m0_ = in.master.p;
  s0_ = in.slave.p;
  hold_ = in.slave.p;
  if (b == Behavior::safe && in.slave.contact.in_contact)  // back off along the contact normal
    hold_ = in.slave.p + in.slave.contact.normal * o_.backoff_m;
  if (b == Behavior::scan && scan_) scan_->start(in.slave, in.t);
  have_origin_ = false;
}

ImpedanceSpec TeleOp::master_spec(const TeleOpInput& in, Vec3* normal) {
  const FixtureGeometry& f = *in.fixture;
  const FixtureSpec fs = fixture_spec(f.surface, f.curve, f.curve_error_m, in.slave.p, o_.fixture);
  *normal = fs.normal;
  ImpedanceSpec s = fs.spec;
  if (!s.enabled) return s;
  s.p_c = to_master(s.p_c);  // the registration and the scale map the origin
  s.R_c = o_.R_task_master.transpose() * s.R_c;  // {C}'s axes in the master base
  // A new snapshot under the tool: start the origin where the old one was and move it over.
  if (f.version != version_ && have_origin_) {
    swap_offset_ = last_origin_ - s.p_c;
    const double k = std::max(o_.fixture.surface.stiffness_N_m, o_.fixture.curve.stiffness_N_m);
    swap_len_ = std::max(o_.min_swap_ramp_s, k * swap_offset_.norm() / o_.swap_force_rate_N_s);
    swap_t0_ = in.t;
  }
  const double a = swap_len_ > 0.0 ? std::clamp((in.t - swap_t0_) / swap_len_, 0.0, 1.0) : 1.0;
  s.p_c += (1.0 - a) * swap_offset_;
  last_origin_ = s.p_c;
  have_origin_ = true;
  // Gains ramp in after a behaviour change.
  const double g = o_.switch_ramp_s > 0.0 ? std::clamp((in.t - switched_t_) / o_.switch_ramp_s, 0.0, 1.0) : 1.0;
  s.k_pos *= g, s.k_neg *= g, s.b_pos *= g, s.b_neg *= g, s.a_pos *= g, s.a_neg *= g;
  return s;
}

TeleOpOutput TeleOp::update(const TeleOpInput& in) {
  TeleOpOutput out;
  // A fault holds the safe state; once it is cleared (an explicit command) the robot holds.
  if (in.fault) requested_ = Behavior::hold;
  const Behavior want = in.fault ? Behavior::safe : requested_;
  if (first_ || want != behavior_) {
    enter(want, in);
    first_ = false;
  }
  if (hold_pending_ && behavior_ == Behavior::hold) {
    hold_ = hold_target_;
    hold_pending_ = false;
  }
  // The clutch re-anchors: while pressed the slave stays; on release, motion resumes from here.
  // An operator who is not there is a clutch that stays pressed: the slave holds, no VF force.
  const bool disengaged = in.master.clutch || !in.master.operator_present;
  if (disengaged != clutched_) {
    clutched_ = disengaged;
    m0_ = in.master.p;
    s0_ = in.slave.p;
  }
  SlaveCommand& c = out.slave;
  double force = 0.0;
  const int version = in.fixture ? in.fixture->version : -1;
  switch (behavior_) {
    case Behavior::hold:
    case Behavior::safe:
      c.x_des = hold_;
      break;
    case Behavior::follow:
      c.x_des = clutched_ ? s0_ : to_task(in.master.p);
      c.x_dot_ff = clutched_ ? Vec3::Zero() : Vec3(o_.scale * (o_.R_task_master * in.master.v));
      break;
    case Behavior::vf: {
      c.x_des = clutched_ ? s0_ : to_task(in.master.p);
      c.x_dot_ff = clutched_ ? Vec3::Zero() : Vec3(o_.scale * (o_.R_task_master * in.master.v));
      c.motion_dir = c.x_dot_ff;
      Vec3 n = Vec3::Zero();
      if (in.fixture) out.master.spec = master_spec(in, &n);
      if (clutched_ || !o_.render_vf) out.master.spec.enabled = false;
      if (clutched_) n.setZero();  // disengaged: the slave holds, pressing on nothing
      c.n = n;  // the hybrid law presses along the model normal
      force = n.squaredNorm() > 0.5 ? o_.force_N : 0.0;
      break;
    }
    case Behavior::scan:
      if (scan_) {
        c = scan_->update(in.slave, in.t, &out.contact, &out.contact_recorded);
        force = c.force_N;
        if (scan_->done()) requested_ = Behavior::hold;
      }
      break;
  }
  version_ = version;
  if (!out.master.spec.enabled) have_origin_ = false;
  // The slave's force target moves at a bounded rate (no force step on a switch).
  const double step = o_.force_rate_N_s * in.dt;
  force_cmd_ += std::clamp(force - force_cmd_, -step, step);
  c.force_N = c.n.squaredNorm() > 0.5 ? force_cmd_ : 0.0;
  out.behavior = behavior_;
  out.fixture_version = version;
  return out;
}

}  // namespace vfreg::robot
