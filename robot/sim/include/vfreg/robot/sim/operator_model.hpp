#pragma once
// A simulated surgeon's hand on the master, to reproduce the user study (section 5) without
// people: it means to follow a path at a steady speed, its aim lags the intention (first-order),
// it trembles (physiological tremor ~9 Hz plus a little noise), and it holds the handle through
// a spring-damper, so it yields to and pushes against the forces the master renders. Seeded;
// RT-safe after construction.

#include <random>

#include "vfreg/geometry/types.hpp"
#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

struct OperatorOptions {
  double speed_m_s = 0.005;  // along the intended path
  double lag_s = 0.15;       // first-order lag of the aim behind the intention
  double tremor_m = 1e-4;    // amplitude of the tremor
  double tremor_hz = 9.0;
  double noise_m = 3e-5;  // white jitter of the aim
  double hand_stiffness_N_m = 150.0;
  double hand_damping_N_s_m = 4.0;
  // A slow wander of the aim off the path (Ornstein-Uhlenbeck: this standard deviation, this
  // correlation time): the drift a person's hand shows that a fixture can take out.
  double wander_m = 0.0;
  double wander_tau_s = 0.5;
  // Speed-accuracy trade-off: the intention advances at speed / (1 + d / slowdown_m), d the
  // handle's distance from the point meant; 0: it advances at `speed` whatever happens.
  double slowdown_m = 0.0;
  std::uint64_t seed = 1;
};

class OperatorModel {
 public:
  // `path_m`: the intended path (≥ 2 points, metres, master frame). Throws std::invalid_argument.
  OperatorModel(geometry::Points path_m, const OperatorOptions& options = {});

  // The hand's force on the handle at time t, given where the handle is and how it moves.
  Vec3 hand_force(double t, const Vec3& handle, const Vec3& handle_velocity);
  Vec3 intended(double t) const;  // the point of the path the operator means at t
  Vec3 aim() const { return aim_; }
  bool finished(double t) const;  // the intention has reached the path's end
  double path_length() const { return arc_[arc_.size() - 1]; }

 private:
  geometry::Points path_;
  Eigen::VectorXd arc_;
  OperatorOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Vec3 aim_;
  double last_t_ = 0.0;
  double progress_ = 0.0;  // arc length meant, with slowdown_m > 0
  Vec3 phase_;
  Vec3 wander_ = Vec3::Zero();
  double progress_at(double t) const;
};

}  // namespace vfreg::robot
