#pragma once
// The operator's console on vfreg-robot's standard input (`--console`), read on the main thread —
// never a real-time one — without blocking it (poll). One command a line:
//   hold | follow | vf | scan | safe   request that behaviour (TeleOp switches with its gain ramp)
//   clear                              clear a FAULT (the robot then holds)
//   status                             print the behaviour, fault, fixture version, slave position
//   quit                               end the run
// Unknown commands are answered with the list.

#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "robot_process.hpp"

namespace vfreg::robot::app {

// Lines from a file descriptor as they arrive; next() never waits.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  std::optional<std::string> next();
  bool ended() const { return ended_ && buffer_.empty(); }

 private:
  int fd_;
  std::string buffer_;
  bool ended_ = false;
};

// Runs one command line; false at `quit`.
// `on_clear` runs after a fault was cleared (the dVRK links latch onto their console again).
bool console_command(RobotProcess& robot, const std::string& line, std::ostream& out,
                     const std::function<void()>& on_clear = {});

}  // namespace vfreg::robot::app
