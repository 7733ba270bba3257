#include "vfreg/robot/safety/supervisor.hpp"

#include <cmath>
#include <limits>

#include "vfreg/robot/control/vf_law.hpp"

namespace vfreg::robot {
namespace {

bool finite(const ImpedanceSpec& s) {
  return s.R_c.allFinite() && s.p_c.allFinite() && s.k_pos.allFinite() && s.k_neg.allFinite() &&
         s.b_pos.allFinite() && s.b_neg.allFinite() && s.a_pos.allFinite() && s.a_neg.allFinite();
}

bool finite(const SlaveCommand& c) {
  return c.x_des.allFinite() && c.x_dot_ff.allFinite() && c.n.allFinite() &&
         std::isfinite(c.force_N) && c.motion_dir.allFinite();
}

}  // namespace

bool closes_loop_on_force(Behavior b) {
  return b == Behavior::vf || b == Behavior::scan;
}

Supervisor::Supervisor(const SafetyOptions& o, rt::FaultLatch& latch) : o_(o), latch_(latch) {}

bool Supervisor::check_force(const Vec3& f, std::int64_t now_ns) {
  if (!f.allFinite()) {
    latch_.trip(rt::FaultReason::non_finite, now_ns, 3);
    return false;
  }
  if (f.norm() > o_.force_limit_N) {
    latch_.trip(rt::FaultReason::force_limit, now_ns, 3);
    return false;
  }
  return true;
}

void Supervisor::gate(MasterCommand& m, const MasterState& ms, SlaveCommand& s,
                      const SlaveState& ss, std::int64_t now_ns) {
  if (!finite(m.spec) || !finite(s) || !ms.p.allFinite() || !ms.v.allFinite()) {
    latch_.trip(rt::FaultReason::non_finite, now_ns, 4);
    m.spec = ImpedanceSpec{};
    s = SlaveCommand{};
    s.x_des = ss.p.allFinite() ? ss.p : Vec3::Zero();
    return;
  }
  if (!m.spec.enabled) return;
  // A console that renders servo_ci itself knows no cap: scale the spec's gains so that its
  // force at the master's state now is within the limit (between two cycles it may pass it by
  // what 2 ms of motion adds; the simulated master and servo_jf cap every LLC cycle).
  m.spec.max_force_N = std::numeric_limits<double>::infinity();
  const double f = vf_force(m.spec, ms.p, ms.v).norm();
  if (f > o_.master_force_limit_N) {
    const double k = o_.master_force_limit_N / f;
    m.spec.k_pos *= k, m.spec.k_neg *= k, m.spec.b_pos *= k, m.spec.b_neg *= k;
    m.spec.a_pos *= k, m.spec.a_neg *= k;
  }
  m.spec.max_force_N = o_.master_force_limit_N;
}

const char* Supervisor::refusal(Behavior b) const {
  if (closes_loop_on_force(b) && !o_.has_force_sensor)
    return "it closes a loop on force and this slave has no force sensor (--ati)";
  return nullptr;
}

}  // namespace vfreg::robot
