#include "vfreg/robot/estimation/contact_estimator.hpp"

namespace vfreg::robot {

void ContactEstimator::reset() {
  window_.fill(Vec3::Zero());
  sum_.setZero();
  next_ = count_ = 0;
  e_ = {};
}

const ContactEstimate& ContactEstimator::update(const Vec3& f_s, const Vec3& x_ee,
                                                const Vec3& x_dot) {
  if (!f_s.allFinite() || !x_ee.allFinite() || !x_dot.allFinite()) return e_;  // sample dropped
  Vec3 f = f_s;
  if (o_.friction_compensation && x_dot.norm() > o_.min_speed_m_s) {
    const Vec3 t = x_dot.normalized();
    f -= f.dot(t) * t;  // ref. [30]: friction acts along the motion
  }
  // 30-sample moving average; the sum is recomputed on wrap so rounding cannot drift.
  sum_ += f - window_[next_];
  window_[next_] = f;
  next_ = (next_ + 1) % kWindow;
  if (count_ < kWindow) ++count_;
  if (next_ == 0) {
    sum_.setZero();
    for (int i = 0; i < count_; ++i) sum_ += window_[i];
  }
  const Vec3 mean = sum_ / count_;
  const double magnitude = mean.norm();
  e_.samples = count_;
  e_.force_N = magnitude;
  e_.in_contact = e_.in_contact ? magnitude > o_.contact_off_N : magnitude > o_.contact_on_N;
  if (e_.in_contact) {
    e_.normal = mean / magnitude;                     // n̂ = f̄_s / ‖f̄_s‖
    e_.point = x_ee - e_.normal * o_.probe_radius_m;  // x_cont = x_EE − n̂·r
  }
  return e_;
}

}  // namespace vfreg::robot
