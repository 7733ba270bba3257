#pragma once
// The hardware a run drives, built from the configuration: nothing (--backend sim: the process
// simulates everything), a dVRK console (its PSM, and its MTM with --dvrk-mtm-listen), or a
// Cartesian stage (--stage, with a dVRK MTM as master or the simulated one), each with an ATI
// Net F/T (--ati) or, for the stage, its own tip force. Not real-time: the process borrows the
// arms and the sensor, whose control calls are.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "config.hpp"
#include "vfreg/robot/control/psm_kinematics.hpp"
#include "vfreg/robot/hw/force_sensor.hpp"
#include "vfreg/robot/hw/master_arm.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"

namespace vfreg::robot::app {

class Backend {
 public:
  // Opens every device's socket; throws ConfigError (a bad calibration file, address) or
  // std::runtime_error (a port taken).
  explicit Backend(const RobotConfig& c);
  ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  bool hardware() const;
  void start();  // the devices' I/O threads; the sensor's bias when asked
  void stop();
  // The dVRK links take the next source that makes their arm ready as the console (after a
  // fault is cleared). Any thread.
  void relatch();
  // Waits until every device is ready (an arm ENABLED and homed, data flowing), saying which one
  // it waits for and why every couple of seconds. False after timeout_s, `why` the last reason.
  bool wait_ready(double timeout_s, std::string* why);

  // Once ready: empty when vfreg's PSM kinematics agree with the console's own pose of the tip
  // within 2 mm (or there is nothing to check against); else why not, naming the instrument.
  std::string instrument_mismatch();

  MasterArm* master();  // null: simulate the master
  SlaveArm* slave();    // null: simulate the slave (and the tissue, and the sensor)
  ForceSensor* sensor();
  PsmKinematics psm_kinematics() const;  // the PSM's own (the MLC inverts what it reads with)

  // `devices` of --stats: one entry each {name, received, malformed, lost, reordered,
  // stale_trips, rate_hz} and what else the device counts.
  nlohmann::json devices_json() const;

 private:
  struct Devices;
  std::unique_ptr<Devices> d_;
};

// The PSM kinematics of --psm-tool (a name validate() accepted).
PsmKinematics psm_tool(const RobotConfig& c);

}  // namespace vfreg::robot::app
