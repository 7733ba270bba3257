#pragma once
// The Cartesian stage's hybrid motion/force MLC of Fig. 5: ẋ_cmd = ẋ_des + ẋ_adm, then eq. 1
// splits it: Ω̄·ẋ_cmd goes to the LLC as a velocity, Ω·f_des as a force; the LLC adds the
// dynamic (mass) compensation. A force-error integral takes out what friction and the contact's
// own dynamics leave. Real-time safe; one object per loop (it keeps that integral).

#include "vfreg/robot/control/hybrid_command.hpp"

namespace vfreg::robot {

struct CartesianMlcOptions {
  double position_gain_1_s = 5.0;  // ẋ_des = K·(x_des − x) + ẋ_ff
  double admittance_m_s_N = 0.005;  // ẋ_adm = −k·(f_des − n̂ᵀf_s)·n̂ (out of contact: approach)
  double force_integral_1_s = 10.0;  // ∫ of the force error added to the force command
  double max_integral_N = 2.0;       // anti-windup
  double max_speed_m_s = 0.02;
};

struct CartesianMlcOutput {
  Vec3 velocity = Vec3::Zero();  // Ω̄·ẋ_cmd, m/s (servo_cv)
  Vec3 force = Vec3::Zero();     // Ω·f_des: the force the tip applies, N (servo_cf)
};

class CartesianMlc {
 public:
  explicit CartesianMlc(const CartesianMlcOptions& options = {}) : o_(options) {}
  // One MLC cycle. `in_contact` gates the integral (reset out of contact).
  CartesianMlcOutput update(const HybridCommand& command, const Vec3& x, const Vec3& f_sensed,
                            bool in_contact, double dt);
  void reset() { integral_ = 0.0; }

 private:
  CartesianMlcOptions o_;
  double integral_ = 0.0;
};

}  // namespace vfreg::robot
