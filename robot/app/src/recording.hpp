#pragma once
// The recording (the paper's rosbag): one CSV row per TeleOp cycle, SI units, task frame for the
// slave and the master's base frame for the master. Columns, in order:
//   time_s, behavior, fixture_version, in_contact, fault,
//   master_x, master_y, master_z, slave_x, slave_y, slave_z, cmd_x, cmd_y, cmd_z,
//   master_fx, master_fy, master_fz, slave_fx, slave_fy, slave_fz
// Written off the real-time threads from the loops' queue, row by row as they are drained (a
// long run keeps none of them in memory); read back by read_recording().

#include <cstdio>
#include <string>
#include <vector>

#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot::app {

// A recording being written: the header on opening, a row per add(). Throws std::runtime_error
// naming --record and the file when it cannot be opened or written.
class RecordingWriter {
 public:
  explicit RecordingWriter(const std::string& path);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  void add(const RecordSample& row);
  void close();  // flushes; throws when anything could not be written

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
};

void write_recording(const std::string& path, const std::vector<RecordSample>& rows);
// Throws std::runtime_error naming the file and line of anything malformed.
std::vector<RecordSample> read_recording(const std::string& path);

}  // namespace vfreg::robot::app
