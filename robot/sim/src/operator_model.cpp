#include "vfreg/robot/sim/operator_model.hpp"

#include <cmath>
#include <stdexcept>

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::robot {

OperatorModel::OperatorModel(geometry::Points path, const OperatorOptions& o)
    : path_(std::move(path)), o_(o), rng_(o.seed) {
  if (path_.rows() < 2 || !path_.allFinite())
    throw std::invalid_argument("OperatorModel: the path needs >= 2 finite points");
  if (!(o.speed_m_s > 0.0) || !(o.lag_s > 0.0))
    throw std::invalid_argument("OperatorModel: speed and lag must be > 0");
  arc_ = geometry::cumulative_arc_length(path_);
  aim_ = path_.row(0).transpose();
  std::uniform_real_distribution<double> u(0.0, 6.283185307179586);
  phase_ = Vec3(u(rng_), u(rng_), u(rng_));
}

double OperatorModel::progress_at(double t) const {
  const double s = o_.slowdown_m > 0.0 ? progress_ : o_.speed_m_s * std::max(t, 0.0);
  return std::min(s, path_length());
}

Vec3 OperatorModel::intended(double t) const {
  return geometry::point_at_arc_length(path_, arc_, progress_at(t));
}

bool OperatorModel::finished(double t) const {
  return (o_.slowdown_m > 0.0 ? progress_ : o_.speed_m_s * t) >= path_length();
}

Vec3 OperatorModel::hand_force(double t, const Vec3& handle, const Vec3& v) {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  if (o_.slowdown_m > 0.0) {
    const double d = (handle - intended(t)).norm();
    progress_ += o_.speed_m_s * dt / (1.0 + d / o_.slowdown_m);
  }
  aim_ += (intended(t) - aim_) * (1.0 - std::exp(-dt / o_.lag_s));  // the lag
  if (o_.wander_m > 0.0 && dt > 0.0) {  // exact OU step
    const double a = std::exp(-dt / o_.wander_tau_s);
    const Vec3 kick(unit_(rng_), unit_(rng_), unit_(rng_));
    wander_ = a * wander_ + o_.wander_m * std::sqrt(1.0 - a * a) * kick;
  }
  const double w = 2.0 * 3.141592653589793 * o_.tremor_hz * t;
  const Vec3 tremor(std::sin(w + phase_.x()), std::sin(w + phase_.y()), std::sin(w + phase_.z()));
  const Vec3 jitter(unit_(rng_), unit_(rng_), unit_(rng_));
  const Vec3 target = aim_ + wander_ + o_.tremor_m * tremor + o_.noise_m * jitter;
  return o_.hand_stiffness_N_m * (target - handle) - o_.hand_damping_N_s_m * v;
}

}  // namespace vfreg::robot
