#include "vfreg/robot/sim/ft_sensor_sim.hpp"

#include <cmath>

namespace vfreg::robot {

FtSensorOptions FtSensorOptions::nano17() {
  return {};
}

FtSensorOptions FtSensorOptions::gamma() {
  FtSensorOptions o;
  o.force_resolution_N = 1.0 / 40.0;
  o.force_noise_N = 1.0 / 40.0;
  o.torque_resolution_Nm = 1.0 / 800.0;
  o.torque_noise_Nm = 1.0 / 800.0;
  return o;
}

SimForceSensor::SimForceSensor(const FtSensorOptions& o) : o_(o), rng_(o.seed) {}

void SimForceSensor::read(double time) {
  if (stalled_) return;
  auto sample = [&](double truth, double bias, double noise, double resolution) {
    const double v = truth + bias + noise * unit_(rng_);
    return resolution > 0.0 ? resolution * std::round(v / resolution) : v;
  };
  for (int i = 0; i < 3; ++i) {
    measured_.wrench.force[i] =
        sample(truth_.force[i], o_.force_bias_N[i], o_.force_noise_N, o_.force_resolution_N);
    measured_.wrench.torque[i] =
        sample(truth_.torque[i], o_.torque_bias_Nm[i], o_.torque_noise_Nm, o_.torque_resolution_Nm);
  }
  measured_.time = time;
}

}  // namespace vfreg::robot
