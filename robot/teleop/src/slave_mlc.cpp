#include "vfreg/robot/teleop/slave_mlc.hpp"

namespace vfreg::robot {

void SlaveMlc::measure(const SlaveArm& arm, Vec3* p, Vec3* v) const {
  *p = T_base_task_.inverse() * arm.measured_cp().translation();
  *v = to_task_vector(arm.measured_cv().linear);
}

PsmSlaveMlc::PsmSlaveMlc(SlaveArm& arm, const PsmKinematics& kinematics, const Pose& T_base_task,
                         const PsmSlaveOptions& o)
    : SlaveMlc(T_base_task),
      arm_(arm),
      k_(kinematics),
      o_(o),
      mlc_(kinematics, arm.measured_js().position.head<6>(), o.mlc),
      R_des_(arm.measured_cp().linear()) {}

void PsmSlaveMlc::reset() {
  mlc_.reset(arm_.measured_js().position.head<6>());
  R_des_ = arm_.measured_cp().linear();
}

Status PsmSlaveMlc::update(const SlaveCommand& c, const SlaveState& s, double dt) {
  const Mat3& R = T_base_task_.linear();
  PsmAdmittanceInput in;
  in.command.x_des = T_base_task_ * c.x_des;
  in.command.x_dot_ff = R * c.x_dot_ff;
  in.command.n = R * c.n;
  in.command.force_N = c.force_N;
  in.T_base_tip = arm_.measured_cp();
  in.f_sensed = R * s.force;
  const Vec6 q = arm_.measured_js().position.head<6>();
  if (o_.optimize_wrist && c.n.squaredNorm() > 0.5 && c.motion_dir.squaredNorm() > 1e-12) {
    // Eq. 2: turn the wrist toward the normal and the stiff direction across the motion,
    // keeping the tip where it is; warm-started from the measured joints each cycle.
    const WristResult w = optimize_wrist(k_, q, in.T_base_tip.translation(), in.command.n,
                                         R * c.motion_dir, o_.wrist);
    R_des_ = k_.forward(w.q).linear();
  }
  in.hold_orientation = true;
  in.R_des = R_des_;
  JointVector goal = JointVector::Zero();
  goal.head<6>() = mlc_.update(in, q, dt);
  return arm_.servo_jp(goal);
}

StageSlaveMlc::StageSlaveMlc(SlaveArm& arm, const CartesianMlcOptions& o)
    : SlaveMlc(Pose::Identity()), arm_(arm), mlc_(o) {}

Status StageSlaveMlc::update(const SlaveCommand& c, const SlaveState& s, double dt) {
  HybridCommand h;
  h.x_des = c.x_des;
  h.x_dot_ff = c.x_dot_ff;
  h.n = c.n;
  h.force_N = c.force_N;
  const CartesianMlcOutput out = mlc_.update(h, s.p, s.force, s.contact.in_contact, dt);
  const Status v = arm_.servo_cv(linear_twist(out.velocity));
  Wrench w;
  w.force = out.force;
  const Status f = arm_.servo_cf(w);
  return v == Status::invalid || f == Status::invalid ? Status::invalid : (v != Status::ok ? v : f);
}

}  // namespace vfreg::robot
