#pragma once
// What the loops hand out, drained off the real-time threads every few milliseconds: the scan's
// contacts (kept: they are the exploration set), and the recorded rows — each written to the
// --record file as it is drained, kept in memory only while a scenario step asks (the trace's
// metrics), and summed into the sensor-force statistics of the hold report. A long run holds no
// more of them than one drain's worth. Not real-time.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "recording.hpp"
#include "robot_process.hpp"

namespace vfreg::robot::app {

class LoopOutput {
 public:
  // record_path empty: nothing written. Throws std::runtime_error when the file cannot be made.
  explicit LoopOutput(const std::string& record_path);

  void drain(RobotProcess& robot);
  const std::vector<ContactSample>& contacts() const { return contacts_; }
  // Keep the rows drained from now on (true), or stop and drop them (false).
  void keep_records(bool keep);
  const std::vector<RecordSample>& kept() const { return kept_; }
  // The sensor's force (its frame) over every row drained, per axis.
  std::array<MeanSd, 3> sensor_force() const;
  void close();  // the recording's last rows; throws when it could not be written

 private:
  std::vector<ContactSample> contacts_;
  std::vector<RecordSample> batch_, kept_;
  bool keep_ = false;
  std::unique_ptr<RecordingWriter> writer_;
  std::size_t rows_ = 0;  // drained so far
  Vec3 mean_ = Vec3::Zero(), m2_ = Vec3::Zero();
};

}  // namespace vfreg::robot::app
