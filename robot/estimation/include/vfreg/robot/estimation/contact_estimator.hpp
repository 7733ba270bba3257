#pragma once
// Contact and surface normal estimation of section 3.1 (Fig. 10): n̂ = f̄_s/‖f̄_s‖ with f̄_s the
// moving average of the last 30 force samples (1 kHz), only while in contact; the contact point
// x_cont = x_EE − n̂·r on the probe sphere of radius r. Contact has hysteresis (on above one
// force, off below a lower one). Optionally the friction component along the tip velocity is
// removed first (ref. [30]). Fixed storage: real-time safe after construction.

#include <array>

#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

struct ContactEstimatorOptions {
  double probe_radius_m = 0.003;       // r of the ball probe
  double contact_on_N = 0.15;          // contact starts above this force
  double contact_off_N = 0.08;         // and ends below this one
  bool friction_compensation = false;  // remove the force component along the tip velocity
  double min_speed_m_s = 1e-4;         // below it, no friction compensation
};

struct ContactEstimate {
  bool in_contact = false;
  Vec3 normal = Vec3::Zero();  // n̂, unit, out of the surface; zero until in contact
  Vec3 point = Vec3::Zero();   // x_cont
  double force_N = 0.0;        // ‖f̄_s‖
  int samples = 0;             // in the average (≤ 30)
};

class ContactEstimator {
 public:
  static constexpr int kWindow = 30;  // section 3.1
  explicit ContactEstimator(const ContactEstimatorOptions& options = {}) : o_(options) { reset(); }

  // One 1 kHz sample: the sensed force on the probe (base frame), the tip position and velocity.
  const ContactEstimate& update(const Vec3& f_s, const Vec3& x_ee, const Vec3& x_dot);
  const ContactEstimate& estimate() const { return e_; }
  void reset();

 private:
  ContactEstimatorOptions o_;
  std::array<Vec3, kWindow> window_;  // Eigen leaves it unset: reset() zeroes it
  Vec3 sum_ = Vec3::Zero();
  int next_ = 0, count_ = 0;
  ContactEstimate e_;
};

}  // namespace vfreg::robot
