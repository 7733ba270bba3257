#include "console.hpp"

#include <poll.h>
#include <unistd.h>

#include <array>
#include <sstream>

namespace vfreg::robot::app {

std::optional<std::string> LineReader::next() {
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (ended_) {
      if (buffer_.empty()) return std::nullopt;
      std::string line;
      line.swap(buffer_);
      return line;
    }
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return std::nullopt;
    std::array<char, 512> chunk;
    const ssize_t n = ::read(fd_, chunk.data(), chunk.size());
    if (n <= 0) {
      ended_ = true;
      continue;
    }
    buffer_.append(chunk.data(), static_cast<std::size_t>(n));
  }
}

bool console_command(RobotProcess& robot, const std::string& line, std::ostream& out,
                     const std::function<void()>& on_clear) {
  std::istringstream words(line);
  std::string cmd;
  words >> cmd;
  for (const Behavior b : {Behavior::hold, Behavior::follow, Behavior::vf, Behavior::scan,
                           Behavior::safe}) {
    const char* name = to_string(b);  // the behaviour's own name is its command
    if (cmd != name) continue;
    if (b == Behavior::scan && !robot.can_scan()) {
      out << "scan: no scan plan in this scenario (use --scenario explore)\n";
    } else if (const char* why = robot.supervisor().refusal(b)) {
      (void)robot.send({Command::Kind::behavior, b, Vec3::Zero()});  // counted as refused
      out << cmd << ": refused: " << why << '\n';
    } else if (!robot.send({Command::Kind::behavior, b, Vec3::Zero()})) {
      out << cmd << ": command queue full, try again\n";
    } else {
      out << "requested " << name << '\n';
    }
    out.flush();  // a script on a pipe reads each answer as it comes
    return true;
  }
  if (cmd == "clutch" || cmd == "present") {  // the footpedals' inputs, by hand
    std::string v;
    words >> v;
    if (v != "on" && v != "off") {
      out << cmd << ": on | off\n";
    } else {
      if (cmd == "clutch") robot.set_clutch(v == "on");
      if (cmd == "present") robot.set_operator_present(v == "on");
      out << cmd << ' ' << v << '\n';
    }
  } else if (cmd == "clear") {
    const bool was = robot.fault().tripped();
    robot.fault().clear();
    if (was && on_clear) on_clear();
    out << (was ? "fault cleared; holding\n" : "no fault\n");
  } else if (cmd == "status") {
    const TeleOpStatus s = robot.status();
    out << "behavior " << to_string(s.behavior) << ", fault "
        << (robot.fault().tripped() ? rt::to_string(robot.fault().reason()) : "none")
        << ", fixture version " << s.fixture_version << ", slave " << s.slave_p.transpose() * 1e3
        << " mm" << (s.in_contact ? ", in contact" : "")
        << (robot.operator_present() ? "" : ", operator away") << ", t " << s.time << " s\n";
  } else if (cmd == "quit" || cmd == "exit") {
    return false;
  } else if (!cmd.empty()) {
    out << "commands: hold follow vf scan safe clutch on|off present on|off clear status quit\n";
  }
  out.flush();
  return true;
}

}  // namespace vfreg::robot::app
