#pragma once
// vfreg-server as a child process (the real binary), for tests that kill it and the load run.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace vfreg::service::testing {

class ServerProcess {
 public:
  // Starts VFREG_SERVER on `listen` (default an ephemeral loopback port) with `data_dir` (or, when
  // `extra` names a --store, that store; the port file still goes beside data_dir); waits for its
  // port file.
  explicit ServerProcess(const std::filesystem::path& data_dir,
                         std::vector<std::string> extra = {},
                         const std::string& listen = "127.0.0.1:0") {
    const std::string port_file =
        (data_dir.parent_path() / (data_dir.filename().string() + ".port")).string();
    std::filesystem::remove(port_file);
    std::vector<std::string> args = {VFREG_SERVER, "--listen",  listen,     "--port-file",
                                     port_file,    "--log-level", "error"};
    if (std::find(extra.begin(), extra.end(), "--store") == extra.end())
      args.insert(args.end(), {"--data-dir", data_dir.string()});
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end && port_ == 0) {
      std::ifstream in(port_file);
      in >> port_;
      if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~ServerProcess() { stop(SIGTERM); }

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }
  // Sends `signal` and reaps the process; returns its wait status.
  int stop(int signal) {
    if (pid_ <= 0) return 0;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace vfreg::service::testing
