#include "vfreg/robot/control/psm_mlc.hpp"

namespace vfreg::robot {

Vec6 PsmMlc::update(const PsmAdmittanceInput& in, const Vec6& q, double dt) {
  if (!q.allFinite() || !(dt > 0.0)) return goal_;
  const Twist x_dot = psm_admittance(in, o_.admittance);  // Fig. 4: ẋ_cmd
  rates_ = resolved_rates(k_, q, x_dot, dt, o_.rates);
  const Vec6 lead = Vec6::Constant(o_.max_lead);
  goal_ = (goal_ + rates_.q_dot * dt).cwiseMax(q - lead).cwiseMin(q + lead);
  goal_ = goal_.cwiseMax(k_.lower()).cwiseMin(k_.upper());
  return goal_;
}

}  // namespace vfreg::robot
