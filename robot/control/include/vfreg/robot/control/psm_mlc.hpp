#pragma once
// The PSM's slave MLC loop step (Fig. 4 to the LLC): the admittance velocity of psm_admittance,
// resolved rates at the measured joints, and a joint goal for servo_jp that advances from the
// previous goal (not from the measured joints, so the LLC's lag does not feed back into the
// goal), held within a band of the measured joints so it cannot run away. Real-time safe.

#include "vfreg/robot/control/psm_admittance.hpp"
#include "vfreg/robot/control/resolved_rates.hpp"

namespace vfreg::robot {

struct PsmMlcOptions {
  PsmAdmittanceOptions admittance;
  ResolvedRateOptions rates;
  double max_lead = 0.02;  // rad / m: how far the goal may run ahead of the measured joints
};

class PsmMlc {
 public:
  PsmMlc(const PsmKinematics& kinematics, const Vec6& q_start, const PsmMlcOptions& options = {})
      : k_(kinematics), o_(options), goal_(q_start) {}

  // One MLC period of length dt: the next joint goal.
  Vec6 update(const PsmAdmittanceInput& input, const Vec6& q_measured, double dt);
  const ResolvedRateResult& last_rates() const { return rates_; }
  // The goal starts again from these joints (after a fault, a re-enable).
  void reset(const Vec6& q) {
    if (q.allFinite()) goal_ = q;
  }

 private:
  PsmKinematics k_;
  PsmMlcOptions o_;
  Vec6 goal_;
  ResolvedRateResult rates_;
};

}  // namespace vfreg::robot
