#pragma once
// Runs a shell command line for a test: its stdout and stderr together, and its exit status.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace vfreg::testing {

inline std::string run_command(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) {
    *code = -1;
    return out;
  }
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace vfreg::testing
