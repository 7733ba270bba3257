#pragma once
// vfreg-server in a class: the Registration and Fixtures services, health and reflection, the
// scheduler and the model store, listening where the configuration says. Tests run it in process
// on an ephemeral loopback port; main() runs it until a signal.

#include <memory>

#include "vfreg/service/config.hpp"
#include "vfreg/service/scheduler.hpp"

namespace vfreg::service {

class Server {
 public:
  // `config` must have been finalize()d. Throws ConfigError if it cannot listen or read its files.
  explicit Server(const ServerConfig& config);
  ~Server();  // shutdown()

  int port() const;  // the bound port (the chosen one when the config said 0)
  void wait();       // until shutdown() from another thread
  // Health NOT_SERVING, watchers ended, running jobs cancelled, then the gRPC server stopped.
  void shutdown();
  SchedulerCounters counters() const;
  int watchers() const;  // WatchFixture streams open now

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfreg::service
