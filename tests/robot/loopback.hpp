#pragma once
// What the hardware backends' loopback tests share: a free UDP port for a client that a fake
// peer must send to before it has spoken, and the configuration for runs that must end clean.

#include <filesystem>
#include <fstream>
#include <string>

#include "vfreg/robot/hw/net/udp.hpp"

namespace vfreg::testing {

inline int free_udp_port() {
  robot::net::UdpSocket s;
  s.bind(robot::net::resolve("127.0.0.1", 0, "free port"), "free port");
  return s.local().port();
}

// " --config FILE" for vfreg-robot runs that must end clean: this VM stalls as a whole for
// 50-80 ms now and then, more under the sanitizers, which 50 ms of staleness would take for a
// dead device. The silence tests keep the real limits.
inline std::string tolerant_config(const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / "tolerant.toml";
  std::ofstream(p) << "stale = 0.4\nstale_cycles = 200\n";
  return " --config " + p.string();
}

}  // namespace vfreg::testing
